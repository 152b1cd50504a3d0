// SPDX-License-Identifier: MIT
// `elbow check` before a run: the time step of the stiffest contact at its largest impact
// speed, the elastic Hertz overlap, and the gas CFL (issue 10, "Stability").
#include "engine/app/exit_codes.hpp"
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <numbers>

using namespace elbow;

namespace {
bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
} // namespace

TEST_CASE("check: the pair entry uses the pair's own m* and k, and the inlet's impact speed") {
  // hv_bend_dry: r = 1.4 mm, rho = 1123, G = 1e7, nu = 0.3. Pair: m* = m/2, R* = r/2,
  // E* = E / (2 (1 - nu^2)); sqrt(m*/k_n) by hand below (3.58 us), so C at 5e-6 s = 1.40.
  // The impact speed is the inlet velocity (7 m/s), so the steps per collision are known.
  Simulation sim(test::scene("scenes/hv_bend_dry.toml"));
  const auto& r = sim.timestep_report();
  REQUIRE(r.contacts.size() == 2);
  const double radius = 0.0014, m = 1123.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
  const double e_star = 2.0 * 1.3 * 1e7 / (2.0 * (1.0 - 0.09));
  const double k_pair = 4.0 / 3.0 * e_star * std::sqrt(0.5 * radius);
  const auto& pair = r.contacts[1];
  CHECK(pair.pair == "particle-particle");
  CHECK(pair.sqrt_m_over_k == doctest::Approx(std::sqrt(0.5 * m / k_pair)).epsilon(1e-12));
  CHECK(pair.sqrt_m_over_k == doctest::Approx(3.58e-6).epsilon(2e-3));
  CHECK(r.fraction == doctest::Approx(1.40).epsilon(3e-3)); // the largest C is the pair's
  CHECK(r.impact_speed == 7.0);
  CHECK(r.impact_source == "inlet.velocity");
  // Hertz collision time 2.868 (m*^2 / (R* E*^2 v))^(1/5) at 7 m/s, by hand.
  const double t_c = 2.868 * std::pow(0.25 * m * m / (0.5 * radius * e_star * e_star * 7.0), 0.2);
  CHECK(pair.steps_per_collision == doctest::Approx(t_c / 5e-6).epsilon(1e-12));
  CHECK(r.steps_per_collision == doctest::Approx(19.17).epsilon(1e-3));
  // Resolved (>= 10 steps), overlap 0.19 < 0.2 of the radius: ok, with the note that says
  // the strict bound is not met and what that costs.
  CHECK(r.verdict == "ok");
  CHECK(has(r.note, "below Elbow's strict 26"));
  CHECK(has(r.note, "use dem.dt <= 3.69e-06 s"));
}

TEST_CASE("check: with gas, the impact speed is the gas-carried particles' calibrated one") {
  // 0.35 x 16 m/s = 5.6 m/s (engine/scene/timestep_check.hpp: the shipped bends' worst overlaps
  // give 0.29-0.30 x) is below the 7 m/s inlet velocity, which stays the estimate; at
  // 30 m/s the gas-carried speed, 10.5 m/s, is above it.
  Simulation sim(test::scene("tests/scenes/pipe_inlet.toml",
                             {"gas.model=simplified", "gas.inlet_velocity=16"}));
  CHECK(sim.timestep_report().impact_speed == 7.0);
  CHECK(sim.timestep_report().impact_source == "inlet.velocity");
  Simulation fast(test::scene("tests/scenes/pipe_inlet.toml",
                              {"gas.model=simplified", "gas.inlet_velocity=30"}));
  CHECK(fast.timestep_report().impact_speed == doctest::Approx(10.5));
  CHECK(has(fast.timestep_report().impact_source, "0.35 x gas.inlet_velocity"));
  // check.impact_speed overrides every estimate.
  Simulation given(test::scene("tests/scenes/pipe_inlet.toml",
                               {"gas.model=simplified", "check.impact_speed=3"}));
  CHECK(given.timestep_report().impact_speed == 3.0);
}

TEST_CASE("check: G = 1e9 at dt = 5e-6 s on the bend is unstable (exit 4), and run refuses it") {
  // The stiff pair: sqrt(m*/k) = 3.58e-7 s at G = 1e9 (x 10^-1 of the 1e7 value: k ~ G), so
  // C = 14; the Hertz collision (~ G^-2/5) lasts 19.17 x 5e-6 / 10^0.8 = 1.52e-5 s: 3.04 steps.
  const std::string set = "--set material.particle.shear_modulus=1e9 "
                          "--set material.wall.shear_modulus=1e9";
  const std::string scene = test::source_path("scenes/hv_bend_dry.toml");
  auto r = test::run_elbow(fmt::format("check '{}' {}", scene, set));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_check_unstable);
  CHECK(has(r.output, "verdict: unstable (particle-particle: 3.04 steps per collision at 7 m/s"));
  CHECK(has(r.output, "use dem.dt <= "));
  const std::string out = test::temp_dir("stiff") + "/run";
  r = test::run_elbow(fmt::format("run '{}' --quiet --out '{}' {}", scene, out, set));
  CHECK(r.exit_code == exit_bad_input);
  CHECK(has(r.output, "dem.dt: 5e-06 s is unstable (particle-particle: 3.04 steps per collision"));
}

TEST_CASE("check: G = 1e3 at 1 m/s passes through the wall, and an impact at 30 m/s on G = 1e7 "
          "overlaps far beyond the limit") {
  const std::string scene = test::source_path("scenes/wall_impact.toml");
  // Elastic Hertz overlap (15 m v^2 / (16 E* sqrt(R)))^(2/5) at G = 1e3, 1 m/s, r = 2 mm:
  // 3.1 mm = 1.57 radii: the centre reaches the wall (the paper: passes through below 1e4).
  auto r = test::run_elbow(fmt::format("check '{}' --set material.particle.shear_modulus=1e3 "
                                       "--set material.wall.shear_modulus=1e3",
                                       scene));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_check_unstable);
  CHECK(has(r.output, "the elastic Hertz overlap at 1 m/s (largest initial particle speed) is "
                      "78.5 % of the diameter: the particle passes through the wall; raise both "
                      "shear moduli 173x (material.particle.shear_modulus = 1.7e+05 Pa, "
                      "material.wall.shear_modulus = 1.7e+05 Pa) to meet it"));
  // 30 m/s on G = 1e7: 0.0394 x 30^0.8 = 0.60 radii (overlap ~ v^(4/5)), above 0.2.
  r = test::run_elbow(
      fmt::format("check '{}' --set 'particle[0].velocity=[0.0, 0.0, -30.0]'", scene));
  CHECK(r.exit_code == exit_ok);
  // In % of the diameter, as `elbow study overlap` and the paper; the moduli that meet the
  // limit: (0.60 / 0.2)^(5/2) = 15.5x.
  CHECK(has(r.output, "verdict: warning (expect overlaps up to 30 % of the diameter at 30 m/s"));
  CHECK(has(r.output, "above dem.overlap_warning (10 % of the diameter): raise both shear moduli "
                      "15.5x (material.particle.shear_modulus = 1.6e+08 Pa"));
}

TEST_CASE("check: a gas-only scene gets its gas CFL checked; far too long a gas step warns") {
  const std::string scene = test::source_path("scenes/hv_bend_gas.toml");
  // Paper: 11.9 m/s, 5e-4 s, 5 mm: CFL ~ 1.5 x 11.9 x 5e-4 / 5e-3 = 1.79, 2 sweeps.
  auto r = test::run_elbow(fmt::format("check '{}'", scene));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_ok);
  CHECK(has(r.output, "gas verdict: ok (CFL 1.79)"));
  CHECK(has(r.output, "2 sweeps per direction"));
  // 16 m/s at 10x the paper's gas step: CFL 24, bounded by 27 sweeps but not accurate.
  r = test::run_elbow(
      fmt::format("check '{}' --set gas.inlet_velocity=16 --set gas.dt=5e-3", scene));
  CHECK(r.exit_code == exit_ok);
  CHECK(has(r.output, "gas verdict: warning (CFL 24 > 3"));
  CHECK(has(r.output, "27 sweeps per direction"));
  CHECK(has(r.output, "use gas.dt <= 0.000625 s"));
}

TEST_CASE("check: the paper's bend time step gets a note, not a warning; energy_test is ok") {
  // The shipped dry bend at 7 m/s: ok (no warning to act on), with the one note on the
  // strict bound. energy_test (C = 1, 37.5 steps, measured 0.0086 %) is ok without a note.
  auto r = test::run_elbow(fmt::format("check '{}'", test::source_path("scenes/hv_bend_dry.toml")));
  CHECK(r.exit_code == exit_ok);
  CHECK(has(r.output, "verdict: ok (C = 1.4, 19.2 steps per collision)"));
  CHECK(has(r.output, "note: particle-particle: 19.2 steps per collision (C = 1.4) is below "
                      "Elbow's strict 26"));
  r = test::run_elbow(fmt::format("check '{}'", test::source_path("scenes/energy_test.toml")));
  CHECK(r.exit_code == exit_ok);
  CHECK(has(r.output, "verdict: ok (C = 1, 37.5 steps per collision)"));
  CHECK_FALSE(has(r.output, "note:"));
}

TEST_CASE("run: the shipped scenes run without warnings; the bend says its note once") {
  // Issue 12: the bend scenes warned on every run (overlap above 0.05 of the radius, C = 1.17
  // above 0.9). Now: the dry H-V bend (0.02 s: the first particles reach the bend wall)
  // prints the strict-bound note once and no warning; energy_test prints neither.
  const std::string out = test::temp_dir("shipped");
  // the probes' averaging windows (from 0.2 s) are moved inside the short run, which would
  // otherwise (rightly) warn that they never opened
  auto r = test::run_elbow(
      fmt::format("run '{}' --out '{}/hv' --set scene.duration=0.02 --set probe[0].t_start=0.01 "
                  "--set probe[1].t_start=0.01 --set probe[2].t_start=0.01",
                  test::source_path("scenes/hv_bend_dry.toml"), out));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_ok);
  CHECK_FALSE(has(r.output, "warning:"));
  const auto first = r.output.find("note: particle-particle: 19.2 steps per collision");
  CHECK(first != std::string::npos);
  CHECK(r.output.find("note: particle-particle", first + 1) == std::string::npos);
  r = test::run_elbow(
      fmt::format("run '{}' --out '{}/e'", test::source_path("scenes/energy_test.toml"), out));
  CHECK(r.exit_code == exit_ok);
  CHECK_FALSE(has(r.output, "warning:"));
  CHECK_FALSE(has(r.output, "note:"));
}

TEST_CASE("check: the shipped coupled bends do not warn of overlaps their runs never reach") {
  // Before the calibration (1.3 x the gas velocity) every run of them warned of overlaps of
  // 35-45 % of the radius; their 3 s runs reach 11-14 %. Now the estimate is the inlet's 7 m/s
  // (above 0.35 x 11.9 and 0.35 x 16 m/s): 14 % of the radius, under the 20 % limit.
  for (const char* scene : {"scenes/hv_bend.toml", "scenes/vh_bend.toml", "scenes/hh_bend.toml"}) {
    CAPTURE(scene);
    const auto r = test::run_elbow(fmt::format("check '{}'", test::source_path(scene)));
    CAPTURE(r.output);
    CHECK(r.exit_code == exit_ok);
    CHECK(has(r.output, "\nverdict: ok ("));
    CHECK(has(r.output, "impact speed                       7 m/s  (inlet.velocity)"));
    CHECK_FALSE(has(r.output, "expect overlaps"));
  }
}
