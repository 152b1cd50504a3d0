// SPDX-License-Identifier: MIT
// Bad input is rejected with "FILE:LINE: key: what is wrong", exit code 2, and no output.
#include "engine/scene/scene_keys.hpp"
#include "tests/support.hpp"
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>

using namespace elbow;

namespace {

const char* base_scene = R"([scene]
duration = 1e-4
gravity = [0.0, 0.0, 0.0]
[dem]
dt = 1e-6
[material.particle]
shear_modulus = 1e7
[[particle]]
position = [0.0, 0.0, 0.01]
radius = 0.002
)";

// Writes base_scene with `line` appended (or replacing the line that starts with `replace`),
// runs `elbow run`, and checks exit code 2, the message and that nothing was written.
void expect_error(const std::string& extra, const std::string& message,
                  const std::string& set = "") {
  const std::string file = test::write_temp_file("bad.toml", std::string(base_scene) + extra);
  const std::string out = test::temp_dir("out") + "/run";
  const auto r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}' {}", file, out, set));
  CAPTURE(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find(message) != std::string::npos);
  CHECK(r.output.find('\n') == r.output.size() - 1); // one line
  CHECK_FALSE(std::filesystem::exists(out));
}

} // namespace

TEST_CASE("unknown key: named with its line and a suggestion") {
  expect_error("[output]\nsnapshot_intervall = 1.0\n",
               "bad.toml:12: output.snapshot_intervall: unknown key (did you mean "
               "output.snapshot_interval?)");
}

TEST_CASE("wrong type") {
  expect_error("[output]\nmonitor = \"yes\"\n",
               "bad.toml:12: output.monitor: expected true or false");
}

TEST_CASE("negative density is out of range") {
  expect_error("[material.wall]\ndensity = -5.0\n",
               "bad.toml:12: material.wall.density: -5 is out of range: must be > 0");
}

TEST_CASE("restitution outside the range 0 to 1") {
  expect_error("[material.wall]\nrestitution = 1.2\n",
               "bad.toml:12: material.wall.restitution: 1.2 is out of range: must be (0, 1]");
  expect_error("[material.wall]\nrestitution = 0.0\n",
               "bad.toml:12: material.wall.restitution: 0 is out of range: must be (0, 1]");
}

TEST_CASE("Poisson ratio outside the range -1 to 0.5") {
  expect_error("[material.wall]\npoisson = 0.5\n",
               "bad.toml:12: material.wall.poisson: 0.5 is out of range: must be (-1, 0.5)");
}

TEST_CASE("vector of the wrong length") {
  expect_error("[[wall]]\npoint = [0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n",
               "bad.toml:12: wall[0].point: expected an array of 3 numbers, got an array of 2");
}

TEST_CASE("zero wall normal") {
  expect_error("[[wall]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]\n",
               "bad.toml:13: wall[0].normal: must not be the zero vector");
}

TEST_CASE("missing required key in a table array") {
  expect_error("[[wall]]\npoint = [0.0, 0.0, 0.0]\n",
               "bad.toml:11: wall[0].normal: required key is missing");
}

TEST_CASE("TOML syntax error") {
  expect_error("[output\n", "bad.toml:11: parse error:");
}

TEST_CASE("--set is validated like the file") {
  expect_error("", "--set dem.dt=-1: dem.dt: -1 is out of range: must be > 0", "--set dem.dt=-1");
  expect_error("", "--set dem.dtt=1e-6: dem.dtt: unknown key (did you mean dem.dt?)",
               "--set dem.dtt=1e-6");
  expect_error(
      "",
      "--set particle[3].radius=0.001: particle[3].radius: there is no [[particle]] table number 3",
      "--set 'particle[3].radius=0.001'");
}

TEST_CASE("a time step longer than the run") {
  expect_error("", "dem.dt: 0.01 s exceeds scene.duration", "--set dem.dt=0.01");
}

TEST_CASE("bad command line and missing scene file") {
  auto r = test::run_elbow("run --threads 0 scenes/wall_impact.toml");
  CHECK(r.exit_code == 2);
  r = test::run_elbow("run /nonexistent/scene.toml --quiet");
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("/nonexistent/scene.toml") != std::string::npos);
}

TEST_CASE("bad particle file: named with line and column") {
  const std::string csv = test::write_temp_file(
      "p.csv", "x,y,z,vx,vy,vz,radius\n0,0,0.01,0,0,0,0.002\n0,0,abc,0,0,0,0.002\n");
  const std::string scene = test::write_temp_file(
      "s.toml", fmt::format("[scene]\nduration = 1e-4\n[particles]\nfile = '{}'\n", csv));
  const auto r =
      test::run_elbow(fmt::format("run '{}' --quiet --out '{}/o'", scene, test::temp_dir("o")));
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("p.csv:3: z: 'abc' is not a finite number") != std::string::npos);
}

TEST_CASE("bad HDF5 particle file") {
  const std::string h5 = test::write_temp_file("restart.h5", "this is not hdf5");
  const std::string scene = test::write_temp_file(
      "s.toml", fmt::format("[scene]\nduration = 1e-4\n[particles]\nfile = '{}'\n", h5));
  const auto r =
      test::run_elbow(fmt::format("run '{}' --quiet --out '{}/o'", scene, test::temp_dir("o")));
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("restart.h5: not a readable HDF5 file") != std::string::npos);
}

TEST_CASE("bad HDF5 restart file: one line naming it, exit 2, nothing written") {
  // --restart with a file that is not HDF5, and with an HDF5 file that is not a restart
  // file (a particle snapshot's layout: the truncated and foreign variants of a real
  // checkpoint are in test_checkpoint).
  const std::string text = test::write_temp_file("checkpoint.h5", "this is not hdf5");
  const std::string out = test::temp_dir("restart_out");
  auto r = test::run_elbow(fmt::format("run '{}' --restart '{}' --out '{}/o'",
                                       test::source_path("scenes/wall_impact.toml"), text, out));
  CHECK(r.exit_code == 2);
  CHECK(r.output == "elbow: " + text + ": not an HDF5 file (truncated or corrupted?)\n");
  CHECK_FALSE(std::filesystem::exists(out + "/o"));
  const std::string dir = test::temp_dir("restart_snapshot");
  r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}/run'",
                                  test::source_path("scenes/wall_impact.toml"), dir));
  REQUIRE(r.exit_code == 0);
  r = test::run_elbow(fmt::format("run --restart '{0}/run/particles.h5' --out '{0}/o'", dir));
  CHECK(r.exit_code == 2);
  CHECK(r.output == "elbow: " + dir +
                        "/run/particles.h5: not an Elbow restart file (no elbow_file = "
                        "\"restart\")\n");
  CHECK_FALSE(std::filesystem::exists(dir + "/o"));
}

TEST_CASE("the scene-key reference page is in sync with the key declaration") {
  // docs/scene_keys.md is generated by `elbow keys`; regenerate it with
  //   build/elbow keys > docs/scene_keys.md
  CHECK(test::read_file(test::source_path("docs/scene_keys.md")) == scene_keys_markdown());
}
