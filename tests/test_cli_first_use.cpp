// SPDX-License-Identifier: MIT
// What a first user meets (issue 12): commands listed and typos caught, errors that match
// what was typed, --version, `elbow keys PREFIX`, honest progress, the end-of-run report,
// summary.json's command line, and `elbow new pipe`. Each test runs the command and checks
// its exit code and the line it prints.
#include "components/pipe_geometry.hpp"
#include "elbow_revision.hpp" // generated at build time: ELBOW_VERSION, ELBOW_GIT_REVISION
#include "engine/run/progress.hpp"
#include "tests/support.hpp"
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

using namespace elbow;

namespace {
bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// tests/scenes/pipe_bend.toml with its bend's turn replaced (line 41).
std::string bend_scene_with_turn(const std::string& turn) {
  std::string text = test::read_file(test::source_path("tests/scenes/pipe_bend.toml"));
  const std::string old = "turn = [0.0, 0.0, 1.0]";
  text.replace(text.find(old), old.size(), "turn = " + turn);
  return test::write_temp_file("turn.toml", text);
}

// docs/outputs.md names every file a run writes, as `DIR/NAME` (gas_00003.h5 as gas_NNNNN.h5,
// probe_map_sD3.csv as probe_map_NAME.csv).
void check_files_documented(const nlohmann::json& files) {
  const std::string doc = test::read_file(test::source_path("docs/outputs.md"));
  for (const auto& f : files) {
    std::string name = std::filesystem::path(f.get<std::string>()).filename().string();
    if (name.rfind("probe_map_", 0) == 0) name = "probe_map_NAME" + name.substr(name.rfind('.'));
    for (std::size_t i = 0; i < name.rfind('.'); ++i) // digits of the stem, not of ".h5"
      if (name[i] >= '0' && name[i] <= '9') name[i] = 'N';
    CHECK_MESSAGE(has(doc, "`DIR/" + name + "`"), name);
  }
}
} // namespace

TEST_CASE("--set accepts spaces around '=' and names a key with a space inside") {
  const std::string scene = test::source_path("scenes/energy_test.toml");
  auto r = test::run_elbow(fmt::format("graph '{}' --set 'scene.duration = 0.1'", scene));
  CAPTURE(r.output);
  CHECK(r.exit_code == 0);
  CHECK(has(r.output, fmt::format("scene energy_test ({}), model dem\n", scene)));
  CHECK(test::scene("scenes/energy_test.toml", {"scene.duration = 0.1"}).real("scene.duration") ==
        0.1);
  r = test::run_elbow(fmt::format("graph '{}' --set 'scene. duration=0.1'", scene));
  CHECK(r.exit_code == 2);
  CHECK(
      has(r.output,
          "--set scene. duration=0.1: 'scene. duration' is not a key: a key has no spaces inside"));
}

TEST_CASE("study flags report errors with the flag and the value given") {
  // --speed 0 would give an infinite run; the old message blamed a synthetic --set.
  const auto r =
      test::run_elbow(fmt::format("study overlap --speed 0 --out '{}'", test::temp_dir("study")));
  CAPTURE(r.output);
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "--speed: 0 must be a finite number above 0"));
  CHECK_FALSE(has(r.output, "--set"));
  const auto f = test::run_elbow("study timestep --fraction abc");
  CHECK(f.exit_code == 2);
  CHECK(has(f.output, "--fraction: 'abc' is not a number"));
}

TEST_CASE("elbow, elbow help and elbow bogus list the commands; a typo gets the nearest") {
  auto r = test::run_elbow("");
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "usage: elbow COMMAND"));
  CHECK(has(r.output, "  run     Run a scene"));
  CHECK(has(r.output, "  new     Write a new scene file"));
  r = test::run_elbow("help");
  CHECK(r.exit_code == 0);
  CHECK(has(r.output, "  check   Assess the scene's DEM time step"));
  r = test::run_elbow("bogus");
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "elbow: 'bogus' is not a command\n"));
  CHECK(has(r.output, "  study   Run a Section 3 study of the paper"));
  r = test::run_elbow("rnu");
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "elbow: 'rnu' is not a command (did you mean run?)"));
  r = test::run_elbow("study overlpa");
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "elbow study: 'overlpa' is not one of these (did you mean overlap?):\n"));
  CHECK(has(r.output, "  elbow study timestep  Energy-conservation test (Fig. 3)\n"));
  r = test::run_elbow("new");
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "elbow new: say which:\n  elbow new pipe "));
  r = test::run_elbow("help run");
  CHECK(r.exit_code == 0);
  CHECK(has(r.output, "--set"));
}

TEST_CASE("a misspelt section gets a suggestion, at its line") {
  const std::string file = test::write_temp_file(
      "section.toml",
      "[scene]\nduration = 1e-4\n\n[inlett]\nmass_flux = 31.1\n\n[[probes]]\nstation = 3.0\n");
  auto r = test::run_elbow(fmt::format("check '{}'", file));
  CAPTURE(r.output);
  CHECK(r.exit_code == 2);
  CHECK(has(r.output,
            fmt::format("{}:4: inlett: unknown section [inlett] (did you mean [inlet]?)\n", file)));
  const std::string arrays = test::write_temp_file(
      "arrays.toml", "[scene]\nduration = 1e-4\n\n[[probes]]\nstation = 3.0\n");
  r = test::run_elbow(fmt::format("check '{}'", arrays));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "probes: unknown section [[probes]] (did you mean [[probe]]?)"));
  const std::string nested = test::write_temp_file(
      "nested.toml", "[scene]\nduration = 1e-4\n[material.particel]\ndensity = 1000.0\n");
  r = test::run_elbow(fmt::format("check '{}'", nested));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, ":3: material.particel: unknown section [material.particel] (did you mean "
                      "[material.particle]?)"));
}

TEST_CASE("a bend turn that is not perpendicular is reported at its line with the nearest one") {
  // The bend follows a leg along +x: the nearest perpendicular to (0.5, 0, 1) is its
  // projection (0, 0, 1); the cosine is 0.5 / sqrt(1.25) = 0.447.
  std::string file = bend_scene_with_turn("[0.5, 0.0, 1.0]");
  auto r = test::run_elbow(fmt::format("check '{}'", file));
  CAPTURE(r.output);
  CHECK(r.exit_code == 2);
  CHECK(has(r.output,
            fmt::format("{}:41: geometry.segment[1].turn: [0.5, 0, 1] is not perpendicular to the "
                        "axis [1, 0, 0] arriving at the bend (cosine 0.447); the nearest "
                        "perpendicular turn is [0, 0, 1]\n",
                        file)));
  file = bend_scene_with_turn("[-2.0, 0.0, 0.0]");
  r = test::run_elbow(fmt::format("check '{}'", file));
  CHECK(r.exit_code == 2);
  CHECK(
      has(r.output, ":41: geometry.segment[1].turn: [-2, 0, 0] is parallel to the axis [1, 0, 0]"));
}

TEST_CASE("--version prints the version and the git revision baked in at configure time") {
  const auto r = test::run_elbow("--version");
  CHECK(r.exit_code == 0);
  CHECK(r.output == fmt::format("elbow {} (git {})\n", ELBOW_VERSION, ELBOW_GIT_REVISION));
  CHECK(std::string(ELBOW_GIT_REVISION).size() >= 4); // a revision, or "unknown" outside git
}

TEST_CASE("elbow keys PREFIX prints one key or one section") {
  auto r = test::run_elbow("keys inlet.mass_flux");
  CHECK(r.exit_code == 0);
  CHECK(r.output == "inlet.mass_flux  (number, kg/(m^2 s), default 0, >= 0)\n"
                    "    Solids mass flux G_s inserted over the inlet face (0: no inlet).\n");
  r = test::run_elbow("keys probe");
  CHECK(r.exit_code == 0);
  CHECK(has(r.output, "probe[].station  (number, required, >= 0)"));
  CHECK(has(r.output, "probe[].t_start"));
  CHECK_FALSE(has(r.output, "inlet."));
  r = test::run_elbow("keys inlet.mass_flx");
  CHECK(r.exit_code == 2);
  CHECK(has(r.output,
            "elbow: keys inlet.mass_flx: no such key or section (did you mean inlet.mass_flux?)"));
}

TEST_CASE("the ETA follows the recent rate and the trend, not the average since the start") {
  // A step change: 10 s of wall time at 1 simulated s per wall s, then 40 s at 0.1. The
  // average since the start is 14 / 50 = 0.28; the ETA must use the recent 0.1.
  RateEstimator rate(1.0);
  double wall = 0, sim = 0;
  rate.add(wall, sim);
  for (int k = 0; k < 10; ++k)
    rate.add(wall += 1.0, sim += 1.0);
  CHECK(rate.rate() == doctest::Approx(1.0));
  for (int k = 0; k < 40; ++k)
    rate.add(wall += 1.0, sim += 0.1);
  CHECK(rate.rate() == doctest::Approx(0.1));
  // 36 simulated seconds left of a 50 s run: 360 s at the recent rate (129 s at the average).
  CHECK(rate.eta(50.0) == doctest::Approx(360.0));
  CHECK(RateEstimator().eta(1.0) < 0); // no rate yet: "ETA ?"

  // A pipe that fills up: the wall cost of a simulated second grows linearly, c(s) = 1 + 30 s,
  // sampled once per 0.1 simulated s (the log lines of a 1 s run). At s = 0.3 the true
  // remaining time is the integral of c from 0.3 to 1: 0.7 + 15 (1 - 0.09) = 14.35 s. The
  // recent rate alone would say 0.7 c(0.25) = 5.95 s (the issue: "ETA 2 s" at 0.3 s of a 35 s
  // run); the trend must get within 5 % (exact for a linear cost but for the segment means).
  RateEstimator filling(0.5);
  double w = 0;
  filling.add(0.0, 0.0);
  for (int k = 1; k <= 3; ++k) {
    const double s0 = 0.1 * (k - 1), s1 = 0.1 * k;
    w += (s1 - s0) + 15.0 * (s1 * s1 - s0 * s0); // integral of c over the interval
    filling.add(w, s1);
  }
  CHECK(filling.eta(1.0) == doctest::Approx(14.35).epsilon(0.05));
  ProgressStatus status;
  status.particles = 812;
  status.pressure_drop = 41.23;
  CHECK(progress_line(0.3, 35, 60000, 9000, status, 4320) ==
        "t = 0.3 / 35 s  step 60000  9000 steps/s  812 in pipe  dp 41.23 Pa  ETA 72 min");
}

TEST_CASE("run: progress lines, the results before the profiler, every file written") {
  // The dry H-V pipe for 0.02 s: the inlet has run 4000 steps at 31.1 kg/(m^2 s), no particle
  // reaches the outlet yet, and the probe at s/D = 3 sees none (its window opens at 0.2 s).
  const std::string out = test::temp_dir("report") + "/hv";
  const auto r = test::run_elbow(fmt::format("run '{}' --out '{}' --set scene.duration=0.02",
                                             test::source_path("scenes/hv_bend_dry.toml"), out));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(has(r.output, "t = 0.01 / 0.02 s  step 2000  "));
  CHECK(has(r.output, " in pipe  ETA "));
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  const auto& p = s["particles"];
  CHECK(has(r.output,
            fmt::format("particles: {} inserted, 0 removed (0 at the outlet, 0 back out of the "
                        "inlet), {} in the pipe, 0 escaped\n",
                        p["inserted"].get<int>(), p["final"].get<int>())));
  CHECK(has(r.output, "mass flux: requested 31.1 kg/(m^2 s), achieved "));
  CHECK(has(r.output, "probe sD3 (3 D after the bend, window 0.2 s to end): 0 crossings\n"));
  CHECK(has(r.output, "files written:\n  " + out + "/summary.json\n  " + out + "/particles.h5\n"));
  CHECK(has(r.output, "  " + out + "/pipe.xdmf\n"));
  CHECK(r.output.find("files written:") < r.output.find("time per system:"));
  // The windows never opened: a warning for each probe, and no empty plot.
  CHECK(has(r.output,
            "warning: probe sD10: its averaging window never opened (t_start = 0.2 s, the run "
            "ended at 0.02 s); lower probe[].t_start or lengthen scene.duration"));
  CHECK_FALSE(std::filesystem::exists(out + "/probes_distribution.png"));
  // summary.json: the command as typed and the overrides; probes named by s/D.
  CHECK(s["command"].get<std::string>().find("run ") != std::string::npos);
  CHECK(s["command"].get<std::string>().find("--set scene.duration=0.02") != std::string::npos);
  CHECK(s["overrides"] == nlohmann::json::array({"scene.duration=0.02"}));
  CHECK(s["probes"][0]["probe"] == "sD3");
  CHECK(s["probes"][0]["station_D"] == 3.0);
  // Each stage's step and count, and the report's first line says which steps (a coupled
  // run's "steps" once were gas steps beside the DEM "dt").
  CHECK(s["ticks"] == 4000);
  CHECK(s["time_steps"]["dem"] == nlohmann::json{{"dt", 5e-6}, {"steps", 4000}});
  CHECK(s["time_steps"]["tick"] == "one DEM step");
  CHECK_FALSE(s["time_steps"].contains("gas"));
  CHECK_FALSE(s.contains("dt"));
  CHECK(has(r.output, "hv_bend_dry: 4000 DEM steps of 5e-06 s, 0.02 s simulated in "));
  CHECK(has(test::read_file(out + "/probes.csv"), "probe,station_D,bin,"));
  for (const auto& f : s["files"])
    CHECK_MESSAGE(std::filesystem::exists(f.get<std::string>()), f);
  check_files_documented(s["files"]);
  const std::string xdmf = test::read_file(out + "/pipe.xdmf");
  CHECK(has(xdmf, "TopologyType=\"Quadrilateral\""));
  CHECK(has(xdmf, "pipe.h5:/points"));
}

TEST_CASE("--quiet hides progress only: results and warnings still show") {
  // C = 1.17 at the paper's dt gives the time-step warning on this scene.
  const std::string out = test::temp_dir("quiet") + "/hv";
  const auto r =
      test::run_elbow(fmt::format("run '{}' --quiet --out '{}' --set scene.duration=0.01 "
                                  "--set probe[0].t_start=0",
                                  test::source_path("scenes/hv_bend_dry.toml"), out));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(has(r.output, "ETA"));
  CHECK(has(r.output, "particles: "));
  CHECK(has(r.output, "warning: probe sD5: its averaging window never opened"));
  CHECK_FALSE(has(r.output, "warning: probe sD3"));
}

TEST_CASE("a gas-only summary reports no DEM time step, and the pressure drop") {
  // Two gas steps of the H-V gas scene (5e-4 s each): the gas block carries its own dt.
  const std::string out = test::temp_dir("gasonly") + "/g";
  const auto r = test::run_elbow(fmt::format("run '{}' --out '{}' --set scene.duration=1e-3",
                                             test::source_path("scenes/hv_bend_gas.toml"), out));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  CHECK_FALSE(s.contains("dt"));
  CHECK(s["gas"]["dt"] == 5e-4);
  CHECK(has(r.output, "dp "));
  CHECK(has(r.output, fmt::format("gas: pressure drop {:.4g} Pa over",
                                  s["gas"]["pressure_drop_Pa"].get<double>())));
  CHECK_FALSE(has(r.output, "particles: "));
  CHECK(has(r.output, "  " + out + "/gas_grid.h5\n"));
  CHECK(has(r.output, "  " + out + "/gas_00000.h5\n"));
  check_files_documented(s["files"]);
  // The gas pictures: plane and section with cells outside the pipe blank, and the pressure
  // along the pipe (scripts/render_gas.py finds the scene through summary.json).
  const auto py =
      std::system(fmt::format("/usr/bin/python3 '{}' '{}' '{}/hv' --plane y=0 --section z=0.1",
                              test::source_path("scripts/render_gas.py"), out, out)
                      .c_str());
  CHECK(py == 0);
  for (const char* png : {"hv_plane.png", "hv_section.png", "hv_pressure.png"})
    CHECK_MESSAGE(std::filesystem::exists(out + "/" + png), png);
}

TEST_CASE("elbow new pipe writes a scene with the turns worked out, which loads and runs") {
  // Inlet along +x; "up" turns it to +z; +y then turns the vertical leg towards +y, and
  // "left" of a +y heading (seen from above) is -x.
  const std::string dir = test::temp_dir("newpipe");
  const std::string file = dir + "/my_pipe.toml";
  auto r = test::run_elbow(
      fmt::format("new pipe --diameter 0.05 --leg 0.5 --bend up:0.05 --leg 0.3 "
                  "--bend +y --leg 0.2 --bend left:0.1:45 --leg 0.4 --probe 3 --out '{}'",
                  file));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output ==
        fmt::format("wrote {0}: 7 pieces; next: elbow check {0} && elbow run {0}\n", file));
  const Params p = Params::load(file, {});
  CHECK(p.text("scene.name") == "my_pipe");
  CHECK(p.vec3("geometry.segment[1].turn") == Vec3(0, 0, 1));
  CHECK(p.vec3("geometry.segment[3].turn") == Vec3(0, 1, 0));
  CHECK(p.vec3("geometry.segment[5].turn") == Vec3(-1, 0, 0));
  CHECK(p.real("geometry.segment[5].angle") == 45.0);
  CHECK(p.real("geometry.segment[5].bend_radius") == 0.1);
  CHECK(p.real("probe[0].station") == 3.0);
  // The file exists: refused unless --force.
  r = test::run_elbow(fmt::format("new pipe --diameter 0.05 --leg 0.5 --out '{}'", file));
  CHECK(r.exit_code == 2);
  CHECK(has(
      r.output,
      fmt::format("elbow: --out {}: the file exists; choose another name or add --force", file)));
  // A direction that cannot be a turn names the flag and the value.
  r = test::run_elbow(
      fmt::format("new pipe --diameter 0.05 --leg 0.5 --bend up --bend up --out '{}/x.toml'", dir));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output,
            "elbow: --bend up: the pipe already runs that way there (axis [0.0, 0.0, 1.0])"));
  r = test::run_elbow(
      fmt::format("new pipe --diameter 0.05 --bend up:0.02 --out '{}/x.toml'", dir));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output,
            "elbow: --bend up:0.02: bend radius 0.02 m must exceed the pipe radius 0.025 m"));
  CHECK_FALSE(std::filesystem::exists(dir + "/x.toml"));
  // A scene that would not load names the file asked for, never its unfinished copy
  // (x.toml.part, as it once did), and leaves neither behind.
  r = test::run_elbow(fmt::format(
      "new pipe --diameter 0.05 --leg 0.5 --bend up --leg 0.5 --probe 100 --out '{}/x.toml'", dir));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, fmt::format("elbow: {}/x.toml:", dir)));
  CHECK(has(r.output, "probe[0].station: 100 D lies past the outlet"));
  CHECK(has(r.output, "(not written)\n"));
  CHECK_FALSE(has(r.output, ".part"));
  CHECK_FALSE(std::filesystem::exists(dir + "/x.toml"));
  CHECK_FALSE(std::filesystem::exists(dir + "/x.toml.part"));
  // The V-H case with gas: a vertical inlet; "left" is not defined on a vertical pipe.
  r = test::run_elbow(fmt::format(
      "new pipe --diameter 0.05 --inlet-axis up --leg 0.5 --bend left --out '{}/x.toml'", dir));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output,
            "elbow: --bend left: left and right are not defined where the pipe runs vertically "
            "(axis [0.0, 0.0, 1.0]); name the direction: +x, -x, +y or -y\n"));
  r = test::run_elbow(fmt::format(
      "new pipe --diameter 0.05 --inlet-axis up --leg 0.5 --bend +x --leg 1.0 "
      "--gas simplified --gas-velocity 16 --particle-velocity 5 --probe 3 --out '{}/vh.toml'",
      dir));
  REQUIRE(r.exit_code == 0);
  const Params vh = Params::load(dir + "/vh.toml", {});
  CHECK(vh.vec3("geometry.inlet_axis") == Vec3(0, 0, 1));
  CHECK(vh.vec3("geometry.segment[1].turn") == Vec3(1, 0, 0));
  CHECK(vh.text("gas.model") == "simplified");
  CHECK(vh.real("gas.inlet_velocity") == 16.0);
  CHECK(vh.real("gas.cell_size") == 0.005); // D/10, the paper's 5 mm
  // With gas, the shipped bends' tuning (scenes/vh_bend.toml): before, an untuned scene that
  // ran slower (refresh every 10, no overlap) and averaged the start-up (probes from 0 s).
  const Params shipped = Params::load(test::source_path("scenes/vh_bend.toml"), {});
  for (const char* key : {"gas.inlet_profile", "gas.turbulence"})
    CHECK_MESSAGE(vh.text(key) == shipped.text(key), key);
  for (const char* key : {"coupling.refresh_steps"})
    CHECK_MESSAGE(vh.integer(key) == shipped.integer(key), key);
  CHECK(vh.boolean("coupling.overlap") == shipped.boolean("coupling.overlap"));
  CHECK(vh.real("gas.dt") == shipped.real("gas.dt"));
  // The inlet opens after one gas flush: 0.5 m, a quarter of a 0.05 m bend and the 1.0 m
  // leg, 1.5785 m, at 16 m/s = 0.0987 s; the probes' window from a third of the 1 s run.
  // The particle speed as given.
  CHECK(vh.real("inlet.start") == doctest::Approx(0.0987).epsilon(1e-3));
  CHECK(vh.real("probe[0].t_start") == doctest::Approx(1.0 / 3).epsilon(1e-3));
  CHECK(vh.real("inlet.velocity") == 5.0);
  // And it runs.
  r = test::run_elbow(
      fmt::format("run '{}' --quiet --out '{}/run' --set scene.duration=0.005", file, dir));
  CHECK(r.exit_code == 0);
  CHECK(has(r.output, "particles: "));
}

TEST_CASE("the time-step study plot shows at most 6 labelled curves per panel") {
  // 12 fractions, 3 collisions each (a short run): the plot keeps 6 of them per panel.
  const std::string out = test::temp_dir("tsplot");
  const auto r = test::run_elbow(fmt::format("study timestep --collisions 3 --out '{}'", out));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(std::filesystem::exists(out + "/timestep.png"));
  const std::string script = test::source_path("scripts");
  const std::string check = fmt::format(
      "/usr/bin/python3 -c \"import sys, csv; sys.path.insert(0, '{}'); import plot_study as p; "
      "rows = [r for r in csv.DictReader(open('{}/timestep.csv')) if float(r['shear_modulus_Pa']) "
      "== 1e7]; "
      "shown, every = p.shown_fractions(rows); print(len(shown), len(every))\"",
      script, out);
  FILE* pipe = popen(check.c_str(), "r");
  REQUIRE(pipe);
  char line[64] = {};
  CHECK(fgets(line, sizeof line, pipe) != nullptr);
  pclose(pipe);
  CHECK(std::string(line) == "6 12\n");
}

namespace {
// The `elbow` lines of the sh blocks in the README's walkthrough section, in order.
std::vector<std::string> walkthrough_commands() {
  const std::string readme = test::read_file(test::source_path("README.md"));
  const auto begin = readme.find("## Your own pipe, step by step");
  const auto end = readme.find("\n## ", begin + 1);
  std::vector<std::string> commands;
  bool in_sh = false;
  std::size_t pos = begin;
  while (pos < end) {
    const auto eol = readme.find('\n', pos);
    const std::string line = readme.substr(pos, eol - pos);
    if (line.rfind("```", 0) == 0)
      in_sh = !in_sh && line == "```sh";
    else if (in_sh && line.rfind("elbow ", 0) == 0)
      commands.push_back(line.substr(6));
    pos = eol + 1;
  }
  return commands;
}
} // namespace

namespace {
// The lines of the output block in the walkthrough's step 4 ("Read the results").
std::vector<std::string> readme_run_output() {
  const std::string readme = test::read_file(test::source_path("README.md"));
  const auto step = readme.find("**4. Read the results.**");
  const auto open = readme.find("```\n", step);
  const auto close = readme.find("\n```", open + 4);
  std::vector<std::string> lines;
  std::size_t pos = open + 4;
  while (pos < close) {
    const auto eol = readme.find('\n', pos);
    lines.push_back(readme.substr(pos, eol - pos));
    pos = eol + 1;
  }
  return lines;
}
} // namespace

TEST_CASE("README walkthrough: every command it shows runs, in an empty folder") {
  const auto commands = walkthrough_commands();
  REQUIRE(commands.size() == 3); // new pipe, check, run
  const std::string dir = test::temp_dir("walkthrough");
  std::vector<test::CliResult> results;
  for (const auto& c : commands) {
    const test::CliResult r =
        test::run_shell(fmt::format("cd '{}' && '{}' {}", dir, ELBOW_BINARY, c));
    INFO("elbow ", c, "\n", r.output);
    CHECK(r.exit_code == 0);
    results.push_back(r);
  }
  CHECK(has(results[0].output, "wrote my_pipe.toml: 3 pieces"));
  CHECK(has(results[1].output, "verdict: "));
  // The run prints the lines the README quotes, figures and all (the run is deterministic,
  // and the README's figures once went stale: 237 crossings shown, 243 given), except the
  // wall time of the first line; and it writes what step 5 opens in ParaView.
  const std::vector<std::string> shown = readme_run_output();
  REQUIRE(shown.size() >= 5);
  for (const std::string& line : shown) {
    CAPTURE(line);
    if (line.find(" s wall on ") != std::string::npos)
      CHECK(has(results[2].output, line.substr(0, line.find(" simulated in ") + 14)));
    else if (line.find("...") == std::string::npos)
      CHECK(has(results[2].output, line + "\n"));
  }
  CHECK(has(results[2].output, "files written:\n  out/my_pipe/summary.json\n"));
  for (const char* f :
       {"particles.xdmf", "pipe.xdmf", "summary.json", "probes.csv", "probes_distribution.png"})
    CHECK_MESSAGE(std::filesystem::exists(dir + "/out/my_pipe/" + f), f);
}

TEST_CASE("probe plots: the cross-pipe coordinate is xi, the station s/D, the window stated") {
  // scripts/plot_probes.py's labels, asked directly (a PNG cannot be read back for text).
  const std::string py = fmt::format(
      "/usr/bin/python3 -c \"import sys, math; sys.path.insert(0, '{}'); import plot_probes as p; "
      "l = p.Labels('hv_bend_dry'); print(l.across_label()); print(l.station_label({{'station': "
      "3.0}})); "
      "print(p.window_text([{{'window': (0.2, math.nan)}}, {{'window': (1.0, 3.0)}}]))\"",
      test::source_path("scripts"));
  FILE* pipe = popen(py.c_str(), "r");
  REQUIRE(pipe);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe))
    out += buf;
  CHECK(pclose(pipe) == 0);
  CHECK(out == "xi across the pipe  (0 = inner wall of the bend, 1 = outer wall)\n"
               "s/D = 3\n"
               "averaged over t = 0.2 s to end; t = 1 s to 3 s\n");
}

TEST_CASE("a gas-only run of a conveying scene: no probe lines, one note; gas that conveys "
          "nothing or is not incompressible is refused") {
  const std::string hv = test::source_path("scenes/hv_bend.toml");
  const std::string dir = test::temp_dir("gasonly");
  // inlet.mass_flux = 0: the scene has no particles. Before: three "0 crossings" lines and
  // three "averaging window never opened" warnings.
  auto r = test::run_elbow(fmt::format(
      "run '{}' --quiet --force --out '{}/run' --set inlet.mass_flux=0 --set scene.duration=0.01",
      hv, dir));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(has(r.output, "crossings"));
  CHECK_FALSE(has(r.output, "warning: probe"));
  CHECK(has(r.output, "note: the scene has no particles (inlet.mass_flux = 0 and no "
                      "[[particle]]): its 3 probe(s) are not sampled or written\n"));
  CHECK_FALSE(std::filesystem::exists(dir + "/run/probes.csv"));
  CHECK(has(r.output, "gas: pressure drop"));
  CHECK(has(r.output, "hv_bend: 20 gas steps of 0.0005 s, 0.01 s simulated in "));
  // Coupled: gas steps and their DEM sub-steps, each with its own step.
  r = test::run_elbow(fmt::format(
      "run '{}' --quiet --force --out '{}/coupled' --set scene.duration=0.002", hv, dir));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(has(r.output, "hv_bend: 4 gas steps of 0.0005 s (400 DEM steps of 5e-06 s), 0.002 s "
                      "simulated in "));
  const auto coupled = nlohmann::json::parse(test::read_file(dir + "/coupled/summary.json"));
  CHECK(coupled["ticks"] == 4);
  CHECK(coupled["time_steps"]["dem"] == nlohmann::json{{"dt", 5e-6}, {"steps", 400}});
  CHECK(coupled["time_steps"]["gas"] == nlohmann::json{{"dt", 5e-4}, {"steps", 4}});
  CHECK(coupled["time_steps"]["tick"] == "one gas step and its 100 DEM steps");
  // Particles and no gas velocity: before, "gas verdict: ok (CFL 0)".
  r = test::run_elbow(fmt::format("check '{}' --set gas.inlet_velocity=0", hv));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "gas.inlet_velocity: 0 m/s with an inlet of particles (inlet.mass_flux = "
                      "31.1 kg/(m^2 s)): no gas conveys them"));
  // 1,000 m/s: before, only time-step advice.
  r = test::run_elbow(fmt::format("check '{}' --set gas.inlet_velocity=1000", hv));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "gas.inlet_velocity: 1000 m/s is Mach 2.9 in air at 20 °C: the gas solver "
                      "is incompressible, valid to Mach 0.3 (103 m/s)"));
  // The limit itself passes the rule.
  r = test::run_elbow(
      fmt::format("graph '{}' --set gas.inlet_velocity=100 --set dem.allow_unstable=true", hv));
  CHECK(r.exit_code == 0);
}

TEST_CASE("probes after any bend: between the bends of a two-bend pipe, named by their bend") {
  // Before: stations only after the last bend, and the run said "3 D after the bend".
  const std::string dir = test::temp_dir("twobends");
  const std::string file = dir + "/two.toml";
  auto r = test::run_elbow(fmt::format(
      "new pipe --diameter 0.05 --leg 0.3 --bend up --leg 0.3 --bend +y --leg 0.3 --probe 2 "
      "--out '{}'",
      file));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  // Between the bends (2 D up the vertical leg, from bend 1) and past both, still measured
  // from bend 1 (its inner-outer direction carried over).
  std::ofstream(file, std::ios::app) << "\n[[probe]]\nstation = 2.0\nbend = 1\n"
                                        "\n[[probe]]\nstation = 9.0\nbend = 1\n";
  r = test::run_elbow(fmt::format("run '{}' --quiet --force --out '{}/run' --set "
                                  "scene.duration=0.15",
                                  file, dir));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(has(r.output, "probe sD2 (2 D after bend 2 of 2, window 0 s to end): "));
  CHECK(has(r.output, "probe b1sD2 (2 D after bend 1 of 2, window 0 s to end): "));
  CHECK(has(r.output, "probe b1sD9 (9 D after bend 1 of 2, window 0 s to end): "));
  const auto s = nlohmann::json::parse(test::read_file(dir + "/run/summary.json"));
  REQUIRE(s["probes"].size() == 3);
  CHECK(s["probes"][1]["bend"] == 1);
  CHECK(s["probes"][1]["bends"] == 2);
  CHECK(s["probes"][1]["crossings"].get<int>() > 0); // the particles pass between the bends
  // A bend the pipe does not have, and a station past the outlet, name the key.
  r = test::run_elbow(fmt::format("check '{}' --set probe[1].bend=3", file));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "probe[1].bend: bend 3 of a pipe with 2 bend(s): count them along the pipe "
                      "from 1 (0: the last)"));
  r = test::run_elbow(fmt::format("check '{}' --set probe[1].station=30", file));
  CHECK(r.exit_code == 2);
  CHECK(has(r.output, "probe[1].station: 30 D lies past the outlet ("));
  CHECK(has(r.output, "diameters after bend 1)"));
}

TEST_CASE("the line figures of a coupled run: gas and solids rates, mass loading, Froude") {
  // H-V: D = 0.05 m, A = pi 0.025^2 = 1.9635e-3 m^2; gas 11.9 m/s, 1.225 kg/m^3: 84.12 m^3/h,
  // 103.0 kg/h; solids 31.1 kg/(m^2 s) x A = 219.8 kg/h; mu = 219.8 / 103.0 = 2.13;
  // Fr = 11.9 / sqrt(9.81 x 0.05) = 16.99. By hand, independent of the code's formulas.
  const std::string dir = test::temp_dir("line");
  const auto r = test::run_elbow(fmt::format("run '{}' --quiet --force --out '{}' --set "
                                             "scene.duration=0.002",
                                             test::source_path("scenes/hv_bend.toml"), dir));
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  const auto s = nlohmann::json::parse(test::read_file(dir + "/summary.json"));
  const auto& l = s["line"];
  const double area = 3.141592653589793 * 0.025 * 0.025;
  CHECK(l["gas_volume_flow_m3_h"].get<double>() == doctest::Approx(11.9 * area * 3600));
  CHECK(l["gas_volume_flow_m3_h"].get<double>() == doctest::Approx(84.12).epsilon(1e-3));
  CHECK(l["gas_mass_flow_kg_h"].get<double>() == doctest::Approx(103.05).epsilon(1e-3));
  CHECK(l["solids_rate_kg_h"].get<double>() == doctest::Approx(219.83).epsilon(1e-3));
  CHECK(l["mass_loading"].get<double>() == doctest::Approx(2.133).epsilon(1e-3));
  CHECK(l["froude"].get<double>() == doctest::Approx(16.99).epsilon(1e-3));
  CHECK(has(r.output, "line: gas 11.9 m/s, 84.12 m^3/h (103 kg/h), solids 219.8 kg/h, mass "
                      "loading 2.13, Froude 17\n"));
  // The coupled loss breakdown says it includes the solids.
  CHECK(s["gas"]["loss_breakdown"]["includes_solids"] == true);
  CHECK(has(s["gas"]["loss_breakdown"]["note"].get<std::string>(), "include the solids' reaction"));
}
