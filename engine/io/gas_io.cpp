// SPDX-License-Identifier: MIT
// HDF5 + XDMF output of the gas fields (see gas_io.hpp).
#include "engine/io/gas_io.hpp"
#include "engine/io/hdf5_files.hpp"
#include <cstdio>
#include <fstream>
#include <hdf5.h>
#include <stdexcept>
#include <type_traits>

namespace elbow {
namespace {

// A gas output file written under `path`.part and renamed into place by finish(); one
// left unfinished (an exception on the way) is removed (engine/io/hdf5_files.hpp).
struct H5File {
  hid_t id = -1;
  std::string path, part;
  explicit H5File(std::string p) : path(std::move(p)), part(path + ".part") {
    id = H5Fcreate(part.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (id < 0) throw GasOutputError(path + ": cannot create the gas output file");
  }
  void finish() {
    const bool closed = H5Fclose(id) >= 0;
    if (!closed) {
      std::remove(part.c_str());
      id = -1;
      throw GasOutputError(path + ": cannot write (disk full?)");
    }
    id = -1;
    if (std::rename(part.c_str(), path.c_str()) != 0)
      throw GasOutputError(path + ": cannot rename the finished file into place");
  }
  ~H5File() {
    if (id >= 0) abandon_hdf5_file(id, part);
  }
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
};

template <class T>
void write(const H5File& f, const char* name, const T* data, hsize_t rows, hsize_t cols) {
  const hid_t file = f.id;
  const hid_t type = std::is_same_v<T, double> ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT32;
  hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  const hid_t set = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = set >= 0 ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : -1;
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (st < 0) throw GasOutputError(f.path + ": cannot write /" + name + " (disk full?)");
}

std::string attribute(const std::string& name, const std::string& type, const std::string& file,
                      std::size_t n, int cols) {
  const std::string dims =
      cols == 1 ? std::to_string(n) : std::to_string(n) + " " + std::to_string(cols);
  return "      <Attribute Name=\"" + name + "\" AttributeType=\"" + type +
         "\" Center=\"Cell\">\n        <DataItem Dimensions=\"" + dims +
         "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + file + ":/" + name +
         "</DataItem>\n      </Attribute>\n";
}

// The grid file, once: shared corner nodes through a dense node index, the hexahedra, the
// cells' (i, j, k), volume fractions and wall distances.
void write_grid_file(const FluidGrid& g, const std::string& path, FluidOutputSeries& s) {
  const std::size_t n = g.n_fluid;
  const std::size_t nx = g.dims[0] + 1, ny = g.dims[1] + 1, nz = g.dims[2] + 1;
  std::vector<std::int32_t> node_of(nx * ny * nz, -1);
  std::vector<double> nodes;
  std::vector<std::int32_t> topo(8 * n), ijk(3 * n);
  static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                   {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (std::size_t q = 0; q < n; ++q) {
    ijk[3 * q] = g.ci[q];
    ijk[3 * q + 1] = g.cj[q];
    ijk[3 * q + 2] = g.ck[q];
    for (int k = 0; k < 8; ++k) {
      const std::size_t i = g.ci[q] + corner[k][0], j = g.cj[q] + corner[k][1],
                        l = g.ck[q] + corner[k][2];
      std::int32_t& id = node_of[i + nx * (j + ny * l)];
      if (id < 0) {
        id = std::int32_t(nodes.size() / 3);
        nodes.push_back(g.origin[0] + double(i) * g.h);
        nodes.push_back(g.origin[1] + double(j) * g.h);
        nodes.push_back(g.origin[2] + double(l) * g.h);
      }
      topo[8 * q + k] = id;
    }
  }
  H5File f(path);
  write(f, "nodes", nodes.data(), nodes.size() / 3, 3);
  write(f, "topology", topo.data(), n, 8);
  write(f, "ijk", ijk.data(), n, 3);
  write(f, "volume_fraction", g.volume_fraction.data(), n, 1);
  write(f, "wall_distance", g.wall_distance.data(), n, 1);
  f.finish();
  s.n_nodes = nodes.size() / 3;
  s.grid_written = true;
}

// One time's cell fields.
void write_field_file(const GasOutputFields& c, std::size_t n, double time,
                      const std::string& path) {
  std::vector<double> vel(3 * n), S(3 * n);
  for (std::size_t q = 0; q < n; ++q) {
    for (int a = 0; a < 3; ++a) {
      vel[3 * q + a] = c.centre.uc.component(a)[q];
      S[3 * q + a] = c.source.S.component(a)[q];
    }
  }
  H5File f(path);
  write(f, "velocity", vel.data(), n, 3);
  write(f, "pressure", c.pressure.p.data(), n, 1);
  write(f, "nu_t", c.turbulence.nu_t.data(), n, 1);
  write(f, "u_tau", c.turbulence.u_tau.data(), n, 1);
  write(f, "eps_g", c.volume_fraction.eps_g.data(), n, 1);
  write(f, "S", S.data(), n, 3);
  if (!c.energy.k.empty()) {
    write(f, "k", c.energy.k.data(), n, 1);
    write(f, "epsilon", c.dissipation.epsilon.data(), n, 1);
  }
  write(f, "time", &time, 1, 1);
  f.finish();
}

// The series' XDMF index, written to a temporary name and renamed, so a reader never sees
// half a file.
void write_series_index(const FluidOutputSeries& s, std::size_t n, const std::string& grid_name,
                        bool k_epsilon) {
  const std::string xdmf = s.dir + "/" + s.stem + ".xdmf";
  {
    std::ofstream x(xdmf + ".tmp");
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
      << "  <Grid Name=\"gas\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < s.files.size(); ++k) {
      x << "    <Grid Name=\"gas_" << k << "\" GridType=\"Uniform\">\n"
        << "      <Time Value=\"" << s.times[k] << "\"/>\n"
        << "      <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"" << n << "\">\n"
        << "        <DataItem Dimensions=\"" << n << " 8\" NumberType=\"Int\" Precision=\"4\" "
        << "Format=\"HDF\">" << grid_name << ":/topology</DataItem>\n      </Topology>\n"
        << "      <Geometry GeometryType=\"XYZ\">\n        <DataItem Dimensions=\"" << s.n_nodes
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << grid_name
        << ":/nodes</DataItem>\n      </Geometry>\n";
      x << attribute("velocity", "Vector", s.files[k], n, 3)
        << attribute("pressure", "Scalar", s.files[k], n, 1)
        << attribute("nu_t", "Scalar", s.files[k], n, 1)
        << attribute("u_tau", "Scalar", s.files[k], n, 1)
        << attribute("eps_g", "Scalar", s.files[k], n, 1)
        << attribute("S", "Vector", s.files[k], n, 3);
      if (k_epsilon)
        x << attribute("k", "Scalar", s.files[k], n, 1)
          << attribute("epsilon", "Scalar", s.files[k], n, 1);
      x << attribute("volume_fraction", "Scalar", grid_name, n, 1)
        << attribute("wall_distance", "Scalar", grid_name, n, 1);
      x << "    </Grid>\n";
    }
    x << "  </Grid>\n  </Domain>\n</Xdmf>\n";
    x.flush();
    if (!x) {
      std::remove((xdmf + ".tmp").c_str());
      throw GasOutputError(xdmf + ": cannot write (disk full?)");
    }
  }
  if (std::rename((xdmf + ".tmp").c_str(), xdmf.c_str()) != 0)
    throw GasOutputError(xdmf + ": cannot rename the finished file into place");
}

} // namespace

void write_fluid_output(const FluidGrid& g, const GasOutputFields& c, double time,
                        FluidOutputSeries& s) {
  const std::string grid_name = s.stem + "_grid.h5";
  if (!s.grid_written) write_grid_file(g, s.dir + "/" + grid_name, s);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%05zu.h5", s.stem.c_str(), s.files.size());
  const std::string file = buf;
  write_field_file(c, g.n_fluid, time, s.dir + "/" + file);
  s.times.push_back(time);
  s.files.push_back(file);
  write_series_index(s, g.n_fluid, grid_name, !c.energy.k.empty());
}

namespace {

// Rows of a dataset's first dimension, or -1 when the file or dataset cannot be read.
long dataset_rows(const std::string& path, const char* name, double* first_value = nullptr) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return -1;
  long rows = -1;
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  if (d >= 0) {
    const hid_t space = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    if (space >= 0 && H5Sget_simple_extent_dims(space, dims, nullptr) >= 1) rows = long(dims[0]);
    if (space >= 0) H5Sclose(space);
    if (first_value && rows >= 1) {
      std::vector<double> v(static_cast<std::size_t>(rows));
      if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
        rows = -1;
      else
        *first_value = v[0];
    }
    H5Dclose(d);
  }
  H5Fclose(f);
  return rows;
}

} // namespace

void resume_fluid_output(FluidOutputSeries& s, double time) {
  const std::string grid = s.dir + "/" + s.stem + "_grid.h5";
  const long nodes = dataset_rows(grid, "nodes");
  if (nodes < 0)
    throw GasOutputError(grid + ": cannot continue the gas series: the grid file cannot be read");
  s.grid_written = true;
  s.n_nodes = std::size_t(nodes);
  s.times.clear();
  s.files.clear();
  for (std::size_t k = 0;; ++k) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s_%05zu.h5", s.stem.c_str(), k);
    double t = 0;
    if (dataset_rows(s.dir + "/" + buf, "time", &t) < 1) break;
    if (!(t < time)) break; // written at or after the restart time (as the particles')
    s.times.push_back(t);
    s.files.push_back(buf);
  }
}

} // namespace elbow
