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

namespace {

// A unit vector perpendicular to t, continuing `previous` (parallel transport along the
// centreline), so the rings of neighbouring pieces line up without a twist.
Vec3 transported(const Vec3& previous, const Vec3& t) {
  Vec3 u = previous - previous.dot(t) * t;
  if (u.norm() < 1e-6) { // first ring, or a degenerate guess: any perpendicular
    int least = 0;
    for (int c = 1; c < 3; ++c)
      if (std::abs(t[c]) < std::abs(t[least])) least = c;
    u = Vec3::Zero();
    u[least] = 1.0;
    u -= t[least] * t;
  }
  return u.normalized();
}

} // namespace

PipeSurface pipe_surface(const PipeSystem& pipe, int around, double bend_step) {
  PipeSurface out;
  Vec3 u = Vec3::Zero();
  auto ring = [&](const Vec3& centre, const Vec3& tangent) {
    u = transported(u, tangent);
    const Vec3 v = tangent.cross(u);
    const std::int64_t first = std::int64_t(out.points.size());
    for (int k = 0; k < around; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / around;
      out.points.push_back(centre + pipe.radius * (std::cos(phi) * u + std::sin(phi) * v));
    }
    return first;
  };
  auto band = [&](std::int64_t a, std::int64_t b) {
    for (int k = 0; k < around; ++k) {
      const std::int64_t k1 = (k + 1) % around;
      out.quads.push_back({a + k, a + k1, b + k1, b + k});
    }
  };
  for (const PipeSegment& g : pipe.segments) {
    if (g.kind == PipeSegmentSpec::Kind::straight) {
      const std::int64_t a = ring(g.start, g.axis_in);
      band(a, ring(g.end, g.axis_out));
      continue;
    }
    // A bend: the centreline point at angle phi is centre + R (cos phi radial_in + sin phi
    // axis_in), its tangent -sin phi radial_in + cos phi axis_in (exactly on the torus).
    const int n = std::max(1, int(std::ceil(g.angle / bend_step)));
    std::int64_t a = -1;
    for (int j = 0; j <= n; ++j) {
      const double phi = g.angle * j / n;
      const Vec3 c =
          g.bend_centre + g.bend_radius * (std::cos(phi) * g.radial_in + std::sin(phi) * g.axis_in);
      const Vec3 t = (-std::sin(phi) * g.radial_in + std::cos(phi) * g.axis_in).normalized();
      const std::int64_t b = ring(c, t);
      if (a >= 0) band(a, b);
      a = b;
    }
  }
  return out;
}

namespace {

// Written as `part`; messages name `shown` (the file the user will look for).
void write_h5(const PipeSurface& s, const std::string& part, const std::string& shown) {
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

void write_pipe_surface(const PipeSurface& s, const std::string& dir) {
  const std::string h5 = dir + "/pipe.h5", xdmf = dir + "/pipe.xdmf";
  write_h5(s, h5 + ".part", h5);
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
      << "   </Geometry>\n  </Grid>\n </Domain>\n</Xdmf>\n";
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
