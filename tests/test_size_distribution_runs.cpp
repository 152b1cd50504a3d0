// SPDX-License-Identifier: MIT
// Inlet size distributions on runs (docs/dem.md, "Size distributions"): insertion that honours
// each class's mass fraction at the mass flux, the time-step check on the smallest size,
// probes split by size class, and a restart that carries the classes on (Release only:
// scripts/run_tests.sh). The closed forms and draws: tests/test_size_distribution.cpp.
#include "components/size_distribution.hpp"
#include "engine/core/input_error.hpp"
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numbers>

using namespace elbow;

namespace {

// The short H-V pipe of tests/scenes/pipe_inlet.toml (no gas) fed by `inlet` (the [inlet]
// table's body) at 150 kg/(m^2 s), with a probe 0.5 D past the bend over the whole run.
std::string pipe_with_inlet(const std::string& name, const std::string& inlet) {
  std::string text = test::read_file(test::source_path("tests/scenes/pipe_inlet.toml"));
  text = text.substr(0, text.find("[inlet]"));
  text += "[inlet]\nmass_flux = 150.0\nvelocity = 7.0\n" + inlet +
          "\n[output]\nsnapshot_interval = 0.05\n\n[[probe]]\nstation = 0.5\nbins = 5\n";
  return test::write_temp_file(name + ".toml", text);
}

// Three listed sizes: 2.0, 2.8 and 3.6 mm with 20, 50 and 30 % of the mass (given unsorted).
const std::string three_sizes = "size_distribution = \"list\"\n"
                                "[[inlet.size_class]]\ndiameter = 0.0028\nmass_fraction = 0.5\n"
                                "[[inlet.size_class]]\ndiameter = 0.0020\nmass_fraction = 0.2\n"
                                "[[inlet.size_class]]\ndiameter = 0.0036\nmass_fraction = 0.3\n";

RunResult run_quietly(Simulation& sim, const std::string& out) {
  RunOptions options;
  options.progress = false;
  options.plots = false;
  options.out_dir = out;
  return run(sim, options);
}

double sphere_mass(double d, double rho) {
  return rho * std::numbers::pi / 6.0 * d * d * d;
}

} // namespace

TEST_CASE("listed sizes: each class gets its mass fraction of the flux, and the time-step check "
          "takes the smallest") {
  // 0.08 s at 150 kg/(m^2 s) over the 50 mm pipe: 23.6 g, ~2,000 particles. Each class is
  // owed its share and inserts whole particles, so it is short by less than one of its own.
  // The paper's step, 5e-6 s, is stable for 2.8 mm at G = 1e7 Pa and not for 2.0 mm: the
  // scene is refused on its smallest class (the check would pass on the mean size).
  const std::string scene = pipe_with_inlet("three_sizes", three_sizes);
  CHECK_NOTHROW(Simulation(Params::load(pipe_with_inlet("one_size", "particle_radius = 0.0014\n"),
                                        {"scene.duration=0.08"})));
  try {
    Simulation refused(Params::load(scene, {"scene.duration=0.08"}));
    FAIL("a 5e-6 s step on 2.0 mm particles must be refused");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("dem.dt: 5e-06 s is unstable") != std::string::npos);
  }
  Simulation sim(Params::load(scene, {"scene.duration=0.08", "dem.dt=2.5e-6"}));
  CHECK(sim.timestep_report().radius == 0.001);
  const std::string out = test::temp_dir("sizes") + "/out";
  const RunResult result = run_quietly(sim, out);
  REQUIRE(result.completed);
  const Inlet& inlet = sim.world().get<Inlet>();
  const ParticleCounts& counts = sim.world().get<ParticleCounts>();
  const double area = std::numbers::pi * 0.025 * 0.025;
  const double requested = 150.0 * area * counts.insertion_time;
  const double diameters[] = {0.0020, 0.0028, 0.0036}, fractions[] = {0.2, 0.5, 0.3};
  for (std::size_t c = 0; c < 3; ++c) {
    CAPTURE(c);
    const double short_by = fractions[c] * requested - inlet.class_inserted_mass[c];
    CHECK(short_by >= 0.0);
    CHECK(short_by < sphere_mass(diameters[c], 1123.0));
  }
  // only the listed sizes are in the pipe
  for (double r : sim.world().get<ParticleProperties>().radius)
    CHECK((r == 0.0010 || r == 0.0014 || r == 0.0018));
  // the summary's sizes, and the probe split by class: the classes' masses add up to the
  // probe's, each class's profile to 100 %
  const auto summary = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  const auto& sizes = summary["particles"]["sizes"];
  REQUIRE(sizes["classes"].size() == 3);
  CHECK(sizes["classes"][1]["mass_fraction_inserted"].get<double>() ==
        doctest::Approx(0.5).epsilon(0.01));
  CHECK(sizes["smallest_diameter_m"].get<double>() == 0.002);
  const auto& probe = summary["probes"][0];
  REQUIRE(probe["crossings"].get<int>() > 200);
  REQUIRE(probe["by_size"].size() == 3);
  double share = 0;
  for (const auto& c : probe["by_size"]) {
    share += c["mass_share"].get<double>();
    double percent = 0;
    for (const auto& p : c["mass_percent"])
      percent += p.get<double>();
    CHECK(percent == doctest::Approx(100.0).epsilon(1e-9));
  }
  CHECK(share == doctest::Approx(1.0).epsilon(1e-12));
  // what crossed is the inlet's mix: each class's share within 0.1 of its fraction (the
  // particles that crossed in 0.08 s are the first few hundred: a share's sampling error is
  // ~0.03)
  for (std::size_t c = 0; c < 3; ++c)
    CHECK(std::abs(probe["by_size"][c]["mass_share"].get<double>() - fractions[c]) < 0.1);
  const std::string csv = test::read_file(out + "/probes_by_size.csv");
  CHECK(csv.rfind("probe,station_D,size_class,diameter_mm,", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 3 * 5);
}

TEST_CASE("Rosin-Rammler at the inlet: equal-mass classes inserted, sizes inside the range, and "
          "a restart carries the classes on bitwise") {
  const std::string rr = "size_distribution = \"rosin_rammler\"\nrosin_rammler_diameter = 0.0028\n"
                         "rosin_rammler_spread = 3.0\nmin_diameter = 0.0020\n"
                         "max_diameter = 0.0040\nsize_classes = 4\n";
  const std::string scene = pipe_with_inlet("rosin_rammler", rr);
  const std::string dir = test::temp_dir("sizes_rr");
  const std::string set = "--set dem.dt=2.5e-6";
  auto r = test::run_elbow(fmt::format(
      "run '{}' --quiet --out '{}/full' {} --set scene.duration=0.06", scene, dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const auto full = nlohmann::json::parse(test::read_file(dir + "/full/summary.json"));
  const auto& classes = full["particles"]["sizes"]["classes"];
  REQUIRE(classes.size() == 4);
  // 0.06 s: 17.7 g, 4.4 g per class, each short by less than its largest particle
  // (37.6 mg at 4 mm): within 0.9 % of the quarter
  for (const auto& c : classes)
    CHECK(c["mass_fraction_inserted"].get<double>() == doctest::Approx(0.25).epsilon(0.02));
  CHECK(full["timestep"]["particle_radius_m"].get<double>() == 0.0010);
  // stopped mid-way and continued: the same particles (sizes drawn from the same stream)
  r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}/part' {} --set scene.duration=0.0335 "
                                  "--checkpoint-every 0.005",
                                  scene, dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  r = test::run_elbow(fmt::format(
      "run --restart '{}/part/checkpoint.h5' --quiet {} --set scene.duration=0.06", dir, set));
  REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  const auto cont = nlohmann::json::parse(test::read_file(dir + "/part/summary.json"));
  CHECK(full["particles"] == cont["particles"]);
  CHECK(full["probes"] == cont["probes"]);
  CHECK(test::read_file(dir + "/full/probes_by_size.csv") ==
        test::read_file(dir + "/part/probes_by_size.csv"));
}
