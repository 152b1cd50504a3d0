// SPDX-License-Identifier: MIT
// Inlet size distributions (docs/dem.md, "Size distributions"): Rosin-Rammler's closed
// forms and its equal-mass classes; draws whose mass follows the distribution within a class;
// insertion that honours each class's mass fraction at the mass flux; the time-step check on
// the smallest size; probes split by size class; a restart that carries the classes on.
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

TEST_CASE("Rosin-Rammler: R(d') = 1/e, the inverse, equal-mass classes and the 1 % tails") {
  const double d = 0.0028, n = 3.5;
  // the definition: a share 1/e of the mass is coarser than d'
  CHECK(rosin_rammler_finer(d, d, n) == doctest::Approx(1.0 - std::exp(-1.0)).epsilon(1e-14));
  for (double f : {0.01, 0.25, 0.5, 0.9, 0.99})
    CHECK(rosin_rammler_finer(rosin_rammler_diameter_at(f, d, n), d, n) ==
          doctest::Approx(f).epsilon(1e-12));
  // the median: d' (ln 2)^(1/n)
  CHECK(rosin_rammler_diameter_at(0.5, d, n) ==
        doctest::Approx(d * std::pow(std::log(2.0), 1.0 / n)).epsilon(1e-12));
  const SizeDistribution s = rosin_rammler_sizes(d, n, 0.0015, 0.0045, 4);
  REQUIRE(s.classes() == 4);
  CHECK(smallest_diameter(s) == 0.0015);
  CHECK(largest_diameter(s) == 0.0045);
  const double f_lo = rosin_rammler_finer(0.0015, d, n), f_hi = rosin_rammler_finer(0.0045, d, n);
  for (std::size_t c = 0; c < 4; ++c) {
    CAPTURE(c);
    CHECK(s.mass_fraction[c] == 0.25);
    // each class holds a quarter of the truncated distribution's mass
    CHECK(rosin_rammler_finer(s.diameter_hi[c], d, n) -
              rosin_rammler_finer(s.diameter_lo[c], d, n) ==
          doctest::Approx(0.25 * (f_hi - f_lo)).epsilon(1e-10));
    if (c > 0) CHECK(s.diameter_lo[c] == s.diameter_hi[c - 1]);
    // a diameter inside the class maps back to it
    CHECK(class_of(s, class_diameter(s, c)) == c);
  }
  // listed sizes: sorted, nearest-diameter classes, d32 = 1 / sum(w / d)
  const SizeDistribution l = listed_sizes({0.0028, 0.0020, 0.0036}, {0.5, 0.2, 0.3});
  CHECK(l.diameter_lo == std::vector<double>{0.0020, 0.0028, 0.0036});
  CHECK(l.mass_fraction == std::vector<double>{0.2, 0.5, 0.3});
  CHECK(class_of(l, 0.0023) == 0);
  CHECK(class_of(l, 0.0025) == 1);
  CHECK(class_of(l, 0.0040) == 2);
  CHECK(sauter_mean_diameter(l) ==
        doctest::Approx(1.0 / (0.2 / 0.0020 + 0.5 / 0.0028 + 0.3 / 0.0036)).epsilon(1e-14));
}

TEST_CASE("Rosin-Rammler draws: the mass of many particles follows the distribution in a class") {
  // One wide class (d 1-5 mm, d' 2.8 mm, n 2): the mass share of the particles finer than the
  // class's mass median must be 1/2. Drawing the mass distribution without the (d_lo/d)^3
  // acceptance would put too many coarse particles in: 0.13 here, far outside the tolerance.
  // 40,000 draws: the share's sampling error is ~0.004, the tolerance 0.02.
  const SizeDistribution s = rosin_rammler_sizes(0.0028, 2.0, 0.001, 0.005, 1);
  const double median = class_diameter(s, 0);
  std::mt19937_64 rng(7);
  double below = 0, total = 0, smallest = 1, largest = 0;
  for (int k = 0; k < 40000; ++k) {
    const double d = draw_class_diameter(s, 0, rng);
    const double m = d * d * d;
    total += m;
    if (d < median) below += m;
    smallest = std::min(smallest, d);
    largest = std::max(largest, d);
  }
  CHECK(below / total == doctest::Approx(0.5).epsilon(0.04));
  CHECK(smallest >= 0.001);
  CHECK(largest <= 0.005);
  // a listed size draws nothing: the stream is untouched
  std::mt19937_64 a(3), b(3);
  CHECK(draw_class_diameter(listed_sizes({0.002}, {1.0}), 0, a) == 0.002);
  CHECK(a() == b());
}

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
