// SPDX-License-Identifier: MIT
// Gas HDF5 + XDMF output: the files hold the real cell geometry and the fields.
#include "engine/core/gas_stage.hpp"
#include "engine/io/gas_io.hpp"
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <hdf5.h>
#include <sstream>
#include <unistd.h>

using namespace elbow;

namespace {

std::vector<double> read_doubles(const std::string& file, const char* name, hsize_t dims[2]) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t sp = H5Dget_space(d);
  dims[0] = dims[1] = 1;
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  std::vector<double> v(dims[0] * dims[1]);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

} // namespace

TEST_CASE("gas output: HDF5 fields and XDMF on the hexahedral cut-cell grid") {
  const PipeSystem pipe = build_single_bend_pipe(0.05, 0.05, 0.05, 0.05);
  GasSolverSettings s;
  GasRig gas(pipe, s);
  gas.steps(3);
  const auto dir =
      std::filesystem::temp_directory_path() / ("elbow_gas_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  FluidOutputSeries series;
  series.dir = dir.string();
  write_fluid_output(gas.grid(), gas_output_fields(gas.world()), 0.0015, series);
  gas.step();
  write_fluid_output(gas.grid(), gas_output_fields(gas.world()), 0.002, series);
  const std::size_t n = gas.grid().n_fluid;

  hsize_t dims[2];
  const auto vel = read_doubles((dir / "gas_00001.h5").string(), "velocity", dims);
  CHECK(dims[0] == n);
  CHECK(dims[1] == 3);
  // cell-centre velocity of a cell on the inlet axis, half a leg in: about the inlet speed
  const FluidGrid& g = gas.grid();
  const int ci = int((0.0125 - g.origin[0]) / g.h), cj = int((0.001 - g.origin[1]) / g.h),
            ck = int((0.001 - g.origin[2]) / g.h);
  const std::int32_t q = g.dense[ci + std::size_t(g.dims[0]) * (cj + std::size_t(g.dims[1]) * ck)];
  REQUIRE(q >= 0);
  const Vec3Array& u = gas.velocity().u;
  CHECK(vel[3 * q] == doctest::Approx(0.5 * (u.x[q] + u.x[g.nb[1][q]])));
  CHECK(vel[3 * q] > 0.5 * s.inlet_velocity);
  const auto pr = read_doubles((dir / "gas_00001.h5").string(), "pressure", dims);
  CHECK(dims[0] == n);
  CHECK(pr[q] == gas.pressure().p[q]);
  // geometry: every hexahedron is a cube of side h
  const auto nodes = read_doubles((dir / "gas_grid.h5").string(), "nodes", dims);
  CHECK(dims[1] == 3);
  {
    const hid_t f = H5Fopen((dir / "gas_grid.h5").string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "topology", H5P_DEFAULT);
    std::vector<std::int32_t> topo(8 * n);
    H5Dread(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, topo.data());
    H5Dclose(d);
    H5Fclose(f);
    bool cubes = true;
    for (std::size_t c = 0; c < n; ++c)
      for (int a = 0; a < 3; ++a)
        if (std::abs(nodes[3 * topo[8 * c + 6] + a] - nodes[3 * topo[8 * c] + a] - g.h) > 1e-12)
          cubes = false;
    CHECK(cubes);
  }
  std::ifstream x(dir / "gas.xdmf");
  std::stringstream ss;
  ss << x.rdbuf();
  const std::string xml = ss.str();
  CHECK(xml.find("TopologyType=\"Hexahedron\"") != std::string::npos);
  CHECK(xml.find("gas_00000.h5:/velocity") != std::string::npos);
  CHECK(xml.find("gas_00001.h5:/pressure") != std::string::npos);
  CHECK(xml.find("<Time Value=\"0.002\"/>") != std::string::npos);
  std::filesystem::remove_all(dir);
}
