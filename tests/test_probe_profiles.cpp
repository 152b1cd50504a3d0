// SPDX-License-Identifier: MIT
// The gas profile and the solids volume fraction at a probe (docs/outputs.md, "Probes"), on
// a coupled rising leg: the gas the particles see against the bulk velocity, the slip (in a
// rising leg the gas must run faster than the particles it lifts), the fraction against the
// mass it was made from, and the solids' share of the pressure drop against the weight the
// gas holds up there and against the coupled less the gas-only drop (the pressure breakdown).
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <numbers>

using namespace elbow;

TEST_CASE("probe profiles: gas beside the particles in a rising leg, and the solids fraction") {
  // The short H-V pipe with a 0.6 m rising leg, gas at 15 m/s, pellets at 10 kg/(m^2 s) fed
  // at 7 m/s; a probe 4 D after the bend (0.2 m up the rising leg), window 0.15-0.35 s.
  std::string text = test::read_file(test::source_path("tests/scenes/pipe_inlet.toml"));
  text += "\n[[probe]]\nstation = 4.0\nt_start = 0.15\n";
  Simulation sim(Params::load(test::write_temp_file("profile_probe.toml", text),
                              {"gas.model=\"simplified\"", "gas.inlet_velocity=15.0", "gas.dt=5e-4",
                               "scene.duration=0.35", "geometry.segment[2].length=0.6",
                               "inlet.mass_flux=10.0"}));
  RunOptions options;
  options.progress = false;
  options.plots = false;
  options.out_dir = test::temp_dir("probe_profiles") + "/out";
  const RunResult r = run(sim, options);
  REQUIRE(r.completed);
  const auto& p = r.summary["probes"][0];
  REQUIRE(p["crossings"].get<int>() > 100);
  const Probe& probe = sim.world().get<ProbeSet>().probes.front();
  // gas sampled once per gas interval in the window: 0.2 s / 5e-4 s
  CHECK(probe.gas_samples == doctest::Approx(400).epsilon(0.01));
  double mass = 0, rebuilt = 0;
  const double R = 0.025, rho = 1123.0, window = 0.35 - 0.15;
  for (int b = 0; b < 10; ++b) {
    CAPTURE(b);
    const double ug = p["gas_axial_velocity_m_s"][b].get<double>();
    // the developed bulk flow of 15 m/s peaks ~1.2 U on the axis and falls towards the walls
    // (the wall layer at the outer bins): within 0.4-1.4 U everywhere
    CHECK(ug > 0.4 * 15.0);
    CHECK(ug < 1.4 * 15.0);
    const double m = probe.mass[std::size_t(b)];
    mass += m;
    if (m == 0) continue;
    const double vp = probe.axial_mass[std::size_t(b)] / m;
    CHECK(vp < ug); // the gas lifts them: it runs faster
    // the fraction times the strip's area, the particles' axial velocity, their density and
    // the window gives back the mass through the strip (the strip areas: exact disc chords)
    auto left = [&](double xi) {
      const double u = 2.0 * xi - 1.0;
      return R * R * (u * std::sqrt(1.0 - u * u) + std::asin(u) + 0.5 * std::numbers::pi);
    };
    const double area = left((b + 1) / 10.0) - left(b / 10.0);
    rebuilt += p["solids_volume_fraction"][b].get<double>() * area * vp * rho * window;
  }
  CHECK(rebuilt == doctest::Approx(mass).epsilon(1e-9));
  // The solids' share of the pressure drop in the same run (the conveying section): in the
  // rising leg the gas holds up the particles' weight there (held x m g (1 - rho_g / rho_p)
  // over the area) and accelerates them on top of it, so its share is at least that; the
  // horizontal leg carries no weight.
  const auto& pieces = r.summary["conveying"]["pieces"];
  REQUIRE(pieces.size() == 3);
  const auto& rising = pieces[2];
  CHECK(rising["orientation"] == "rising");
  const double m_p = rho * 4.0 / 3.0 * std::numbers::pi * std::pow(0.0014, 3);
  const double weight = rising["held_mean"].get<double>() * m_p * 9.81 * (1.0 - 1.225 / rho) /
                        (std::numbers::pi * R * R);
  CHECK(rising["weight_support_Pa"].get<double>() == doctest::Approx(weight).epsilon(1e-9));
  CHECK(rising["solids_pressure_drop_Pa"].get<double>() > weight);
  CHECK(pieces[0]["weight_support_Pa"].get<double>() == 0.0);
  CHECK(pieces[0]["solids_pressure_drop_Pa"].get<double>() > 0.0); // accelerated by the gas

  // The pressure breakdown (docs/outputs.md, "Pressure breakdown") puts the same solids part
  // beside the gas's own. Against an independent number: the same pipe run without
  // particles. In dilute flow the drops add (Delta p = Delta p_gas + Delta p_solids), so the
  // coupled drop less the gas-only drop is the solids' part: measured 31.3 Pa against 27.8 Pa
  // (11 %; the rising leg 28.0 against 24.5). Within 25 %: the coupled drop is the final
  // field's, the solids' part the window's mean.
  const auto& breakdown = r.summary["pressure_breakdown"];
  REQUIRE(breakdown["pieces"].size() == 3);
  CHECK(breakdown["includes_solids"] == true);
  for (std::size_t k = 0; k < 3; ++k)
    CHECK(breakdown["pieces"][k]["solids_Pa"].get<double>() ==
          pieces[k]["solids_pressure_drop_Pa"].get<double>());
  Simulation gas_only(
      Params::load(test::write_temp_file("profile_probe_gas.toml", text),
                   {"gas.model=\"simplified\"", "gas.inlet_velocity=15.0", "gas.dt=5e-4",
                    "scene.duration=0.35", "geometry.segment[2].length=0.6", "inlet.mass_flux=0"}));
  RunOptions quiet;
  quiet.progress = false;
  const RunResult g = run(gas_only, quiet);
  REQUIRE(g.completed);
  const auto& gas_pieces = g.summary["pressure_breakdown"]["pieces"];
  double added = 0;
  for (std::size_t k = 0; k < 3; ++k)
    added += breakdown["pieces"][k]["pressure_drop_Pa"].get<double>() -
             gas_pieces[k]["pressure_drop_Pa"].get<double>();
  MESSAGE("solids' part " << breakdown["total"]["solids_Pa"].get<double>()
                          << " Pa, coupled less gas-only drop " << added << " Pa");
  CHECK(breakdown["total"]["solids_Pa"].get<double>() == doctest::Approx(added).epsilon(0.25));
  const double rising_added = breakdown["pieces"][2]["pressure_drop_Pa"].get<double>() -
                              gas_pieces[2]["pressure_drop_Pa"].get<double>();
  CHECK(breakdown["pieces"][2]["solids_Pa"].get<double>() ==
        doctest::Approx(rising_added).epsilon(0.25));
}
