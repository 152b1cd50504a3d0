// SPDX-License-Identifier: MIT
#include "engine/io/pipe_surface.hpp"
#include "engine/core/input_error.hpp"
#include "engine/io/hdf5_files.hpp"
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <hdf5.h>
#include <numbers>
#include <stdexcept>

namespace elbow {

PipeSurface pipe_surface(const PipeSystem& pipe, const PipeWallCells& cells) {
  PipeSurface out;
  const int around = cells.around;
  for (double s : cells.ring_s)
    for (int j = 0; j < around; ++j)
      out.points.push_back(wall_point_at(pipe, cells, s, 2.0 * std::numbers::pi * j / around));
  for (std::size_t band = 0; band < cells.bands(); ++band) {
    const std::int64_t a = std::int64_t(band) * around, b = a + around;
    for (int j = 0; j < around; ++j) {
      const std::int64_t j1 = (j + 1) % around;
      out.quads.push_back({a + j, a + j1, b + j1, b + j});
    }
  }
  return out;
}

namespace {

// Written as `part`; messages name `shown` (the file the user will look for).
void write_h5(const PipeSurface& s, const std::vector<SurfaceCellField>& cell_data,
              const SurfaceAttributes& attributes, const std::string& part,
              const std::string& shown) {
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_obj_track_times(fcpl, false);
  const hid_t file = H5Fcreate(part.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  H5Pclose(fcpl);
  if (file < 0) throw InputError(shown + ": cannot create the pipe surface file");
  std::vector<double> xyz;
  for (const Vec3& p : s.points)
    xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  std::vector<std::int64_t> idx;
  for (const auto& q : s.quads)
    idx.insert(idx.end(), q.begin(), q.end());
  bool ok = true;
  auto dataset = [&](const char* name, hid_t type, const void* data, hsize_t rows, hsize_t cols) {
    const hsize_t dims[2] = {rows, cols};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_obj_track_times(dcpl, false);
    const hid_t set = H5Dcreate2(file, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ok = ok && set >= 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
    if (set >= 0) H5Dclose(set);
    H5Pclose(dcpl);
    H5Sclose(space);
  };
  dataset("points", H5T_NATIVE_DOUBLE, xyz.data(), s.points.size(), 3);
  dataset("quads", H5T_NATIVE_INT64, idx.data(), s.quads.size(), 4);
  if (!cell_data.empty()) {
    const hid_t group = H5Gcreate2(file, "cells", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && group >= 0;
    for (const auto& [name, values] : attributes) {
      if (group < 0) break;
      const hsize_t dims[1] = {values.size()};
      const hid_t space = H5Screate_simple(1, dims, nullptr);
      const hid_t attr =
          H5Acreate2(group, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
      ok = ok && attr >= 0 && H5Awrite(attr, H5T_NATIVE_DOUBLE, values.data()) >= 0;
      if (attr >= 0) H5Aclose(attr);
      H5Sclose(space);
    }
    if (group >= 0) H5Gclose(group);
    for (const SurfaceCellField& c : cell_data) {
      if (c.values.size() != s.quads.size() * c.width)
        throw std::logic_error("write_pipe_surface: " + c.name + " does not fit the quads");
      dataset(("cells/" + c.name).c_str(), H5T_NATIVE_DOUBLE, c.values.data(), s.quads.size(),
              c.width);
    }
  }
  if (!ok) {
    abandon_hdf5_file(file, part);
    throw InputError(shown + ": cannot write (disk full?)");
  }
  if (H5Fclose(file) < 0) {
    std::remove(part.c_str());
    throw InputError(shown + ": cannot write (disk full?)");
  }
}

} // namespace

void write_pipe_surface(const PipeSurface& s, const std::string& dir,
                        const std::vector<SurfaceCellField>& cell_data,
                        const SurfaceAttributes& cell_attributes) {
  const std::string h5 = dir + "/pipe.h5", xdmf = dir + "/pipe.xdmf";
  write_h5(s, cell_data, cell_attributes, h5 + ".part", h5);
  {
    std::ofstream f(xdmf + ".part");
    f << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"pipe wall\" GridType=\"Uniform\">\n"
      << fmt::format("   <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"{}\">\n",
                     s.quads.size())
      << fmt::format("    <DataItem Dimensions=\"{} 4\" NumberType=\"Int\" Precision=\"8\" "
                     "Format=\"HDF\">pipe.h5:/quads</DataItem>\n",
                     s.quads.size())
      << "   </Topology>\n   <Geometry GeometryType=\"XYZ\">\n"
      << fmt::format("    <DataItem Dimensions=\"{} 3\" NumberType=\"Float\" Precision=\"8\" "
                     "Format=\"HDF\">pipe.h5:/points</DataItem>\n",
                     s.points.size())
      << "   </Geometry>\n";
    for (const SurfaceCellField& c : cell_data)
      if (c.width == 1)
        f << fmt::format("   <Attribute Name=\"{0}\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
                         "    <DataItem Dimensions=\"{1} 1\" NumberType=\"Float\" "
                         "Precision=\"8\" Format=\"HDF\">pipe.h5:/cells/{0}</DataItem>\n"
                         "   </Attribute>\n",
                         c.name, s.quads.size());
    f << "  </Grid>\n </Domain>\n</Xdmf>\n";
    f.flush();
    if (!f.good()) {
      std::remove((h5 + ".part").c_str());
      std::remove((xdmf + ".part").c_str());
      throw InputError(xdmf + ": cannot write (disk full?)");
    }
  }
  if (std::rename((h5 + ".part").c_str(), h5.c_str()) != 0 ||
      std::rename((xdmf + ".part").c_str(), xdmf.c_str()) != 0)
    throw InputError("cannot rename the pipe surface files into place in " + dir);
}

} // namespace elbow
