// SPDX-License-Identifier: MIT
// The command line: check, graph, keys and run outputs.
#include "engine/app/exit_codes.hpp"
#include "tests/support.hpp"
#include <cstdio>
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

using namespace elbow;

TEST_CASE("check: a far too long time step on the stiff energy test is unstable (exit 4)") {
  // G = 1e9, v = 7 m/s: the Hertz collision lasts 2.49e-5 s, so dt = 5e-5 s cannot
  // resolve it; the step to use gives 26 steps per collision: 2.49e-5 / 26 = 9.59e-7 s
  // (C = 1.44; the energy study measures 0.036 % at C = 1.4). A script can tell the verdict
  // from the exit code alone: exit_check_unstable.
  const auto r = test::run_elbow(
      fmt::format("check '{}' --set dem.dt=5e-5 --set material.particle.shear_modulus=1e9 "
                  "--set material.wall.shear_modulus=1e9",
                  test::source_path("scenes/energy_test.toml")));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_check_unstable);
  CHECK(r.output.find("verdict: unstable (particle-wall: 0.498 steps per collision at 7 m/s") !=
        std::string::npos);
  CHECK(r.output.find("use dem.dt <= 9.59e-07 s") != std::string::npos);
  CHECK(r.output.find("sqrt(m*/k_n)                     6.64663e-07 s  (C = 75.23)") !=
        std::string::npos);
}

TEST_CASE("check: the paper's soft-particle step is ok") {
  const auto r = test::run_elbow(
      fmt::format("check '{}' --set dem.dt=5.98e-6 --set material.particle.shear_modulus=1e7 "
                  "--set material.wall.shear_modulus=1e7",
                  test::source_path("scenes/energy_test.toml")));
  CHECK(r.exit_code == exit_ok);
  CHECK(r.output.find("verdict: ok") != std::string::npos);
}

TEST_CASE("graph prints the systems with their reads and writes") {
  const auto r =
      test::run_elbow(fmt::format("graph '{}'", test::source_path("scenes/energy_test.toml")));
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("wall_contact") != std::string::npos);
  CHECK(r.output.find("broadphase") == std::string::npos);
  CHECK(r.output.find("writes WallContacts, WallForces") != std::string::npos);
}

TEST_CASE("run writes summary.json with the profile, and HDF5 + XDMF snapshots") {
  const std::string out = test::temp_dir("run") + "/wi";
  const auto r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}'",
                                             test::source_path("scenes/wall_impact.toml"), out));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  CHECK(s["status"] == "completed");
  CHECK(s["ticks"] == 20000);
  CHECK(s["time_steps"]["dem"]["steps"] == 20000);
  CHECK(s["time_steps"]["tick"] == "one DEM step");
  CHECK_FALSE(s["time_steps"].contains("gas"));
  CHECK(s["profile"].size() >= 4);
  CHECK(s["metrics"]["collisions"] == 1);
  CHECK(std::filesystem::exists(out + "/particles.h5"));
  CHECK_FALSE(std::filesystem::exists(out + "/particles.h5.part"));
  const std::string xdmf = test::read_file(out + "/particles.xdmf");
  CHECK(xdmf.find("TopologyType=\"Polyvertex\" NumberOfElements=\"") != std::string::npos);
  CHECK(xdmf.find("NodesPerElement=\"1\"") != std::string::npos); // a vertex per particle
  CHECK(xdmf.find("particles.h5:/snapshots/000001/velocity") != std::string::npos);
  // The vertex cells' connectivity is given: ParaView's default reader (Xdmf3) makes no
  // cells without it (1,887 points, 0 cells: nothing in a Points view).
  CHECK(xdmf.find("NodesPerElement=\"1\"><DataItem Dimensions=\"1\" NumberType=\"Int\" "
                  "Precision=\"4\" Format=\"HDF\">particles.h5:/snapshots/000001/vertex"
                  "</DataItem></Topology>") != std::string::npos);
  // Where Debian's ParaView is installed (paraview, python3-paraview): both its readers load
  // the one particle as one point and one cell.
  if (std::system("command -v pvbatch > /dev/null 2>&1") == 0) {
    const std::string said =
        test::run_shell(fmt::format("pvbatch '{}' '{}/particles.xdmf' 2>/dev/null",
                                    test::source_path("tests/pv_count_cells.py"), out))
            .output;
    CAPTURE(said);
    CHECK(said.find("XDMFReader 1 1\n") != std::string::npos);
    CHECK(said.find("Xdmf3ReaderS 1 1\n") != std::string::npos);
  } else {
    MESSAGE("pvbatch not installed: ParaView's readers not tried");
  }
}

TEST_CASE(
    "an unstable time step is refused with the step to use, or run until the guard stops it") {
  const std::string out = test::temp_dir("unstable") + "/run";
  const std::string scene = test::source_path("scenes/energy_test.toml");
  const std::string set =
      "--set dem.dt=2e-4 --set scene.duration=0.01 "
      "--set material.particle.shear_modulus=1e9 --set material.wall.shear_modulus=1e9";
  auto r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}' {}", scene, out, set));
  CAPTURE(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("--set dem.dt=2e-4: dem.dt: 0.0002 s is unstable") != std::string::npos);
  CHECK(r.output.find("use dem.dt <= 9.59e-07 s") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
  // Run anyway: the first step drives the particle 1.4 mm into the 1e9 wall and it leaves at
  // ~6 km/s; the guard stops the run there (runaway speed, 10 x 7 m/s or at least 100 m/s),
  // before NaN, exit 3, and particles.h5 keeps the good snapshot of t = 0.
  r = test::run_elbow(
      fmt::format("run '{}' --quiet --out '{}' {} --set dem.allow_unstable=true", scene, out, set));
  CHECK(r.exit_code == exit_unstable);
  CHECK(r.output.find("elbow: run failed: particle 0 reached 6.1e+03 m/s at step 1") !=
        std::string::npos);
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  CHECK(s["status"] == "unstable");
  CHECK(s["ticks"] == 1);
  CHECK(s["timestep"]["verdict"] == "unstable");
  CHECK(s["stability"]["overlap_warnings"].get<int>() > 0);
  CHECK(s["stability"]["warnings"].size() >= 2);
  CHECK(std::filesystem::exists(out + "/particles.h5"));
  CHECK_FALSE(std::filesystem::exists(out + "/particles.h5.part"));
}
