// SPDX-License-Identifier: MIT
#include "engine/io/snapshot_writer.hpp"
#include "engine/core/input_error.hpp"
#include "engine/io/hdf5_archive.hpp"
#include "engine/io/hdf5_files.hpp"
#include "engine/io/quiet_hdf5.hpp"
#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <hdf5.h>
#include <numeric>

namespace elbow {
namespace {

// Property lists without modification times, so equal data give byte-identical files.
hid_t untimed(hid_t cls) {
  const hid_t p = H5Pcreate(cls);
  H5Pset_obj_track_times(p, false);
  return p;
}

// Returns false when HDF5 could not write (disk full, ...).
bool write_dataset(hid_t loc, const char* name, hid_t type, const void* data,
                   std::vector<hsize_t> dims) {
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t dcpl = untimed(H5P_DATASET_CREATE);
  const hid_t set = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  bool ok = set >= 0;
  if (ok && dims[0] > 0) ok = H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  if (set >= 0) H5Dclose(set);
  H5Pclose(dcpl);
  H5Sclose(space);
  return ok;
}

void write_string_attribute(hid_t loc, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(1, value.size()));
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value.data());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

void write_double_attribute(hid_t loc, const char* name, double value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(attr);
  H5Sclose(space);
}

} // namespace

SnapshotWriter::SnapshotWriter(std::string dir, std::string stem,
                               const std::string& resolved_config)
    : dir_(std::move(dir)), stem_(std::move(stem)) {
  QuietHdf5 quiet;
  const hid_t fcpl = untimed(H5P_FILE_CREATE);
  file_ = H5Fcreate((h5_path() + ".part").c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  H5Pclose(fcpl);
  if (file_ < 0)
    throw InputError(fmt::format("{}.part: cannot create the snapshot file", h5_path()));
  write_string_attribute(hid_t(file_), "elbow_config", resolved_config);
  const hid_t gcpl = untimed(H5P_GROUP_CREATE);
  const hid_t g = H5Gcreate2(hid_t(file_), "snapshots", H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Gclose(g);
  H5Pclose(gcpl);
}

SnapshotWriter::~SnapshotWriter() {
  if (file_ >= 0) abandon_hdf5_file(hid_t(file_), h5_path() + ".part"); // unfinished
}

void SnapshotWriter::abandon(const std::string& what) {
  abandon_hdf5_file(hid_t(file_), h5_path() + ".part");
  file_ = -1;
  throw InputError(fmt::format("{}: {} (disk full?)", h5_path(), what));
}

void SnapshotWriter::write(const ParticleState& state, const ParticleProperties& props, double time,
                           const Vec3Array* gas_velocity) {
  const std::size_t n = state.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return props.id[a] < props.id[b]; });
  auto pack = [&](const Vec3Array& a) {
    std::vector<double> out(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      out[3 * k] = a.x[order[k]];
      out[3 * k + 1] = a.y[order[k]];
      out[3 * k + 2] = a.z[order[k]];
    }
    return out;
  };
  std::vector<std::int32_t> vertex(n); // the point of each vertex cell (XDMF connectivity)
  std::iota(vertex.begin(), vertex.end(), 0);
  QuietHdf5 quiet;
  const std::string name = fmt::format("snapshots/{:06d}", times_.size());
  const hid_t gcpl = untimed(H5P_GROUP_CREATE);
  const hid_t g = H5Gcreate2(hid_t(file_), name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (g < 0) abandon(fmt::format("cannot write snapshot /{} at t = {:.6g} s", name, time));
  write_double_attribute(g, "time", time);
  const bool gas = gas_velocity && gas_velocity->size() == n;
  // The columns the particle components declare in_snapshots (components/fields.hpp), in
  // declared order, each sorted by id; then the vertex cells.
  bool ok = true;
  auto write_column = [&](std::string_view field, const auto& column) {
    const std::string dataset(field);
    using Column = std::remove_cvref_t<decltype(column)>;
    if constexpr (std::is_same_v<Column, Vec3Array>) {
      const auto packed = pack(column);
      ok = ok && write_dataset(g, dataset.c_str(), H5T_NATIVE_DOUBLE, packed.data(), {n, 3});
    } else {
      using T = typename Column::value_type;
      std::vector<T> sorted(n);
      for (std::size_t k = 0; k < n; ++k)
        sorted[k] = column[order[k]];
      ok = ok && write_dataset(g, dataset.c_str(), native_type<T>(), sorted.data(), {n});
    }
  };
  for_each_snapshot_column(state, write_column);
  for_each_snapshot_column(props, write_column);
  ok = ok && write_dataset(g, "vertex", H5T_NATIVE_INT32, vertex.data(), {n});
  if (ok && gas) {
    const auto u = pack(*gas_velocity), v = pack(state.velocity);
    std::vector<double> slip(u.size());
    for (std::size_t k = 0; k < u.size(); ++k)
      slip[k] = u[k] - v[k];
    ok = write_dataset(g, "gas_velocity", H5T_NATIVE_DOUBLE, u.data(), {n, 3}) &&
         write_dataset(g, "slip", H5T_NATIVE_DOUBLE, slip.data(), {n, 3});
  }
  ok = ok && H5Fflush(hid_t(file_), H5F_SCOPE_LOCAL) >= 0;
  H5Gclose(g);
  if (!ok) abandon(fmt::format("cannot write snapshot /{} at t = {:.6g} s", name, time));
  times_.push_back(time);
  sizes_.push_back(n);
  has_gas_.push_back(gas);
  has_vertex_.push_back(true);
}

void SnapshotWriter::carry_over(const std::string& file, double time) {
  QuietHdf5 quiet;
  const SnapshotData check = read_snapshot(file, 0); // refuses what is not a snapshot file
  (void)check;
  const hid_t src = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (src < 0) throw InputError(fmt::format("{}: not a readable HDF5 file", file));
  struct Close {
    hid_t f;
    ~Close() { H5Fclose(f); }
  } close{src};
  for (std::size_t s = 0;; ++s) {
    const std::string name = fmt::format("snapshots/{:06d}", s);
    if (H5Lexists(src, "snapshots", H5P_DEFAULT) <= 0 ||
        H5Lexists(src, name.c_str(), H5P_DEFAULT) <= 0)
      break;
    const SnapshotData d = read_snapshot(file, long(s));
    // Snapshots from the restart time on belong to the continued run (which writes the one
    // at the restart time itself if it falls on the snapshot interval).
    if (!(d.time < time)) break;
    if (H5Ocopy(src, name.c_str(), hid_t(file_),
                fmt::format("snapshots/{:06d}", times_.size()).c_str(), H5P_DEFAULT,
                H5P_DEFAULT) < 0)
      abandon(fmt::format("cannot copy /{} from {}", name, file));
    times_.push_back(d.time);
    sizes_.push_back(d.radius.size());
    has_gas_.push_back(H5Lexists(src, (name + "/gas_velocity").c_str(), H5P_DEFAULT) > 0);
    has_vertex_.push_back(H5Lexists(src, (name + "/vertex").c_str(), H5P_DEFAULT) > 0);
  }
}

void SnapshotWriter::finish() {
  if (file_ < 0) return;
  { // what the close would write, written first: a failure leaves the file still open
    QuietHdf5 quiet;
    if (H5Fflush(hid_t(file_), H5F_SCOPE_LOCAL) < 0) abandon("cannot write");
  }
  const bool closed = H5Fclose(hid_t(file_)) >= 0;
  file_ = -1;
  if (!closed) {
    std::remove((h5_path() + ".part").c_str());
    throw InputError(fmt::format("{}: cannot write (disk full?)", h5_path()));
  }
  if (std::rename((h5_path() + ".part").c_str(), h5_path().c_str()) != 0)
    throw InputError(
        fmt::format("{}: cannot rename the finished snapshot file into place", h5_path()));
  const std::string h5 = stem_ + ".h5";
  std::string x =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t s = 0; s < times_.size(); ++s) {
    const std::size_t n = sizes_[s];
    const std::string g = fmt::format("{}:/snapshots/{:06d}", h5, s);
    auto item = [&](const char* dataset, int components, const char* type) {
      return fmt::format("<DataItem Dimensions=\"{}{}\" NumberType=\"{}\" Precision=\"8\" "
                         "Format=\"HDF\">{}/{}</DataItem>",
                         n, components > 1 ? fmt::format(" {}", components) : "", type, g, dataset);
    };
    x += fmt::format(
        "   <Grid Name=\"step{}\" GridType=\"Uniform\">\n    <Time Value=\"{:.9g}\"/>\n", s,
        times_[s]);
    // One vertex cell per particle (NodesPerElement 1), its connectivity given: ParaView's
    // default reader (Xdmf3) makes no cells without it (the legacy reader did), and a Points
    // or Surface view then shows nothing. Ready for a sphere glyph scaled by radius.
    if (has_vertex_[s] && n > 0)
      x += fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
                       "NodesPerElement=\"1\">{}</Topology>\n",
                       n,
                       fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"Int\" "
                                   "Precision=\"4\" Format=\"HDF\">{}/vertex</DataItem>",
                                   n, g));
    else
      x += fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
                       "NodesPerElement=\"1\"/>\n",
                       n);
    x += fmt::format("    <Geometry GeometryType=\"XYZ\">{}</Geometry>\n",
                     item("position", 3, "Float"));
    x += fmt::format("    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">{}"
                     "</Attribute>\n",
                     item("velocity", 3, "Float"));
    x += fmt::format("    <Attribute Name=\"angular_velocity\" AttributeType=\"Vector\" "
                     "Center=\"Node\">{}</Attribute>\n",
                     item("angular_velocity", 3, "Float"));
    x += fmt::format("    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">{}"
                     "</Attribute>\n",
                     item("radius", 1, "Float"));
    x += fmt::format("    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">{}"
                     "</Attribute>\n",
                     item("id", 1, "UInt"));
    if (has_gas_[s])
      for (const char* vec : {"gas_velocity", "slip"})
        x += fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Vector\" "
                         "Center=\"Node\">{}</Attribute>\n",
                         vec, item(vec, 3, "Float"));
    x += "   </Grid>\n";
  }
  x += "  </Grid>\n </Domain>\n</Xdmf>\n";
  const std::string xdmf = dir_ + "/" + stem_ + ".xdmf";
  std::ofstream out(xdmf + ".part");
  out << x;
  out.close();
  if (!out || std::rename((xdmf + ".part").c_str(), xdmf.c_str()) != 0) {
    std::remove((xdmf + ".part").c_str());
    throw InputError(fmt::format("{}: cannot write (disk full?)", xdmf));
  }
}

SnapshotData read_snapshot(const std::string& file, long index) {
  H5E_auto2_t old_func;
  void* old_data;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  struct Restore {
    H5E_auto2_t f;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{old_func, old_data};
  auto fail = [&](const std::string& what) -> void {
    throw InputError(fmt::format("{}: {}", file, what));
  };
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) fail("not a readable HDF5 file");
  struct Close {
    hid_t f;
    ~Close() { H5Fclose(f); }
  } close{f};
  hsize_t count = 0;
  const hid_t snaps = H5Gopen2(f, "snapshots", H5P_DEFAULT);
  if (snaps < 0) fail("no /snapshots group (not an Elbow snapshot file)");
  H5Gget_num_objs(snaps, &count);
  H5Gclose(snaps);
  if (count == 0) fail("/snapshots is empty");
  const long s = index < 0 ? long(count) - 1 : index;
  if (s >= long(count)) fail(fmt::format("snapshot {} does not exist (file has {})", s, count));
  const std::string g = fmt::format("snapshots/{:06d}", s);
  SnapshotData d;
  auto read = [&](const char* name, hid_t type, auto& out, std::size_t comps) {
    const std::string path = g + "/" + name;
    const hid_t set = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    if (set < 0) fail(fmt::format("/{}: missing dataset", path));
    const hid_t space = H5Dget_space(set);
    hsize_t dims[2] = {0, 0};
    const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
    if (rank != (comps > 1 ? 2 : 1) || (comps > 1 && dims[1] != comps)) {
      H5Dclose(set);
      fail(fmt::format("/{}: expected shape (N{})", path,
                       comps > 1 ? fmt::format(", {}", comps) : ""));
    }
    out.resize(dims[0] * comps);
    if (!out.empty() && H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
      H5Dclose(set);
      fail(fmt::format("/{}: cannot read", path));
    }
    H5Dclose(set);
  };
  read("position", H5T_NATIVE_DOUBLE, d.position, 3);
  read("velocity", H5T_NATIVE_DOUBLE, d.velocity, 3);
  read("angular_velocity", H5T_NATIVE_DOUBLE, d.angular_velocity, 3);
  read("radius", H5T_NATIVE_DOUBLE, d.radius, 1);
  read("id", H5T_NATIVE_UINT64, d.id, 1);
  const hid_t time_attr = H5Aopen_by_name(f, g.c_str(), "time", H5P_DEFAULT, H5P_DEFAULT);
  if (time_attr < 0) fail(fmt::format("/{}: no time attribute", g));
  const bool time_read = H5Aread(time_attr, H5T_NATIVE_DOUBLE, &d.time) >= 0;
  H5Aclose(time_attr);
  if (!time_read) fail(fmt::format("/{}: cannot read the time attribute", g));
  const std::size_t n = d.radius.size();
  if (d.position.size() != 3 * n || d.velocity.size() != 3 * n || d.id.size() != n)
    fail(fmt::format("/{}: datasets disagree on the particle count", g));
  return d;
}

} // namespace elbow
