// SPDX-License-Identifier: MIT
// What cannot fit is refused at load (file:line, exit 2, nothing written); an inlet that
// falls short of its mass flux says so in the run output and summary.json.
#include "engine/app/exit_codes.hpp"
#include "tests/support.hpp"
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

using namespace elbow;

namespace {
bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
// tests/scenes/pipe_leg.toml with its [[particle]] table replaced by `particle`.
std::string leg_scene(const std::string& particle) {
  std::string text = test::read_file(test::source_path("tests/scenes/pipe_leg.toml"));
  text = text.substr(0, text.find("[[particle]]")) + particle;
  return test::write_temp_file("leg.toml", text);
}
} // namespace

TEST_CASE("load: an inlet mass flux above packing is refused, not left to jam") {
  // 31100 kg/(m^2 s) at 7 m/s needs G_s / (rho_p v) = 31100 / (1123 x 7) = 3.96 of the face
  // volume in solids: more than random close packing (0.64), more than space itself.
  const std::string out = test::temp_dir("flux") + "/run";
  const auto r =
      test::run_elbow(fmt::format("run '{}' --quiet --out '{}' --set inlet.mass_flux=31100",
                                  test::source_path("tests/scenes/pipe_inlet.toml"), out));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_bad_input);
  CHECK(has(r.output, "--set inlet.mass_flux=31100: inlet.mass_flux: 31100 kg/(m^2 s) at "
                      "inlet.velocity = 7 m/s needs a solids volume fraction of 3.96"));
  CHECK(has(r.output, "at most 2987 kg/(m^2 s) here")); // 0.38 x 1123 x 7
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("run: an inlet that falls short of its mass flux by more than 1 % warns loudly") {
  // 3300 kg/(m^2 s) (solids fraction 0.42) is below packing but above what random insertion
  // reaches (0.38 x 1123 x 7 = 2987): the run completes ~9 % short and says so, on stderr
  // (--quiet hides progress only) and in summary.json.
  const std::string out = test::temp_dir("short") + "/run";
  const auto r = test::run_elbow(fmt::format(
      "run '{}' --quiet --out '{}' --set inlet.mass_flux=3300 --set scene.duration=0.005",
      test::source_path("tests/scenes/pipe_inlet.toml"), out));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_ok);
  CHECK(has(r.output, "warning: the inlet delivered "));
  CHECK(has(r.output, "of the requested 3300 kg/(m^2 s)"));
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  const double achieved = s["particles"]["mass_flux_achieved"];
  CHECK(achieved < 0.99 * 3300);
  CHECK(achieved > 0.8 * 3300);
  bool warned = false;
  for (const auto& w : s["stability"]["warnings"])
    warned |= has(w.get<std::string>(), "the inlet delivered");
  CHECK(warned);
  // The shipped scene's own flux is delivered: no such warning.
  const auto ok =
      test::run_elbow(fmt::format("run '{}' --quiet --out '{}2' --set scene.duration=0.005",
                                  test::source_path("tests/scenes/pipe_inlet.toml"), out));
  CHECK(ok.exit_code == exit_ok);
  CHECK_FALSE(has(ok.output, "the inlet delivered"));
}

TEST_CASE("load: a [[particle]] wider than the pipe, or outside it, is refused at its line") {
  // pipe_leg: D = 0.05 m along +x. Radius 0.03 m > the pipe radius 0.025 m.
  std::string scene = leg_scene("[[particle]]\nposition = [0.2, 0.0, 0.0]\nradius = 0.03\n");
  auto r = test::run_elbow(fmt::format("check '{}'", scene));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_bad_input);
  CHECK(has(r.output, "leg.toml:38: particle[0].radius: radius 0.03 m does not fit in the pipe "
                      "(radius 0.025 m)"));
  // Centre 5 mm below the bottom of the pipe.
  scene = leg_scene("[[particle]]\nposition = [0.2, 0.0, -0.03]\nradius = 0.0015\n");
  r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}/o'", scene, test::temp_dir("o")));
  CHECK(r.exit_code == exit_bad_input);
  CHECK(has(r.output, "leg.toml:37: particle[0].position: centre lies outside the pipe, 0.005 m "
                      "beyond its wall"));
  // Overlapping the wall by half its radius (> dem.overlap_warning = 0.2).
  scene = leg_scene("[[particle]]\nposition = [0.2, 0.0, -0.02425]\nradius = 0.0015\n");
  r = test::run_elbow(fmt::format("check '{}'", scene));
  CHECK(r.exit_code == exit_bad_input);
  CHECK(has(r.output, "particle[0].position: overlaps the pipe wall by 0.5 of its radius"));
}

TEST_CASE("load: particles from a CSV that cannot fit are refused with file:line") {
  const std::string csv = test::write_temp_file(
      "p.csv", "x,y,z,vx,vy,vz,radius\n0.2,0,0,0,0,0,0.002\n0.3,0,0,0,0,0,0.03\n");
  std::string text = test::read_file(test::source_path("tests/scenes/pipe_leg.toml"));
  text = text.substr(0, text.find("[[particle]]")) + fmt::format("[particles]\nfile = '{}'\n", csv);
  const std::string scene = test::write_temp_file("leg.toml", text);
  auto r = test::run_elbow(fmt::format("check '{}'", scene));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_bad_input);
  CHECK(has(r.output, "p.csv:3: radius: radius 0.03 m does not fit in the pipe (radius 0.025 m)"));
  const std::string outside =
      test::write_temp_file("q.csv", "x,y,z,vx,vy,vz,radius\n0.3,0.04,0,0,0,0,0.002\n");
  text = test::read_file(test::source_path("tests/scenes/pipe_leg.toml"));
  text = text.substr(0, text.find("[[particle]]")) +
         fmt::format("[particles]\nfile = '{}'\n", outside);
  r = test::run_elbow(fmt::format("check '{}'", test::write_temp_file("leg.toml", text)));
  CHECK(r.exit_code == exit_bad_input);
  CHECK(has(r.output, "q.csv:2: x, y, z: centre lies outside the pipe, 0.015 m beyond its wall"));
}
