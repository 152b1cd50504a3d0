// SPDX-License-Identifier: MIT
// Gas scenes run through Simulation (the stage `elbow run` runs): the bend's loss against
// an independent correlation, the loss breakdown's momentum balance, and gas/DEM
// sub-cycling with particles in the pipe.
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <sstream>

using namespace elbow;

namespace {

double norm(const nlohmann::json& v) {
  return std::sqrt(double(v[0]) * double(v[0]) + double(v[1]) * double(v[1]) +
                   double(v[2]) * double(v[2]));
}

} // namespace

TEST_CASE("gas scene: the H-V bend's loss coefficient and the pipe's pressure drop") {
  // Reference: Idelchik (Handbook of Hydraulic Resistance, diagram 6-1), 90 degree bend of
  // R/D = 1 at Re = 4.05e4: K = A1 B1 k_Re = 1.0 x 0.21 x 11.5 Re^-0.19 = 0.32 beyond the
  // friction of a straight pipe of the same length (downstream recovery included). The
  // window 0.2-0.45 is the spread of the usual correlations at this Re (Ito 1960, Miller
  // 1990 and Idelchik differ by up to ~40 % for R/D = 1). With Blasius friction over the
  // 1.48 m between the stations (57.1 Pa) and the 12 Pa hydrostatic rise it brackets the
  // pressure drop: 86-108 Pa. 0.4 s from the developed inlet profile is ~3 flow-throughs of
  // the pipe: steady to 0.1 Pa (the spread below).
  Simulation sim(test::scene("scenes/hv_bend_gas.toml", {"scene.duration=0.4"}));
  RunOptions options;
  options.progress = false;
  options.plots = false;
  options.out_dir = test::temp_dir("gas_scene") + "/out";
  const RunResult result = run(sim, options);
  REQUIRE(result.completed);
  const auto& gas = result.summary["gas"];
  const auto& b = gas["loss_breakdown"];
  const double K = b["bend_loss_coefficient"], dp = gas["pressure_drop_Pa"];
  MESSAGE("H-V gas: pressure drop " << dp << " Pa, K = " << K);
  CHECK(double(gas["pressure_drop_spread_Pa"]) < 0.5);
  CHECK(K > 0.2);
  CHECK(K < 0.45);
  CHECK(dp > 85.0);
  CHECK(dp < 110.0);
  CHECK(double(b["station_drop_Pa"]) == doctest::Approx(dp).epsilon(1e-3));
  // The breakdown balances: in the inlet leg (straight, nearly developed) the axial forces
  // (end pressure, wall shear) and the momentum-flux change close to 2 % of the end force,
  // since the interior viscous flux across the end planes is negligible there.
  const auto& leg = b["sections"][0];
  CHECK(leg["name"] == "inlet leg");
  CHECK(std::abs(double(leg["residual_N"][0])) < 0.02 * double(leg["end_pressure_force_N"][0]));
  CHECK(double(leg["wall_shear_axial_N"]) < 0); // friction opposes the flow (+x)
  // ... and its wall shear is Blasius' tau_w pi D L within 10 % (as the periodic pipe of
  // test_gas_solver.cpp; the leg starts from the developed 1/7-law profile)
  const double tau_blasius = double(b["blasius_gradient_Pa_m"]) * 0.05 / 4;
  CHECK(-double(leg["wall_shear_axial_N"]) ==
        doctest::Approx(tau_blasius * M_PI * 0.05 * 0.5).epsilon(0.10));
  // the bend turns the flow: the wall pushes it up (+z) and back (-x)
  const auto& bend = b["sections"][1];
  CHECK(bend["name"] == "bend 1");
  CHECK(double(bend["wall_pressure_force_N"][2]) > 0);
  CHECK(double(bend["wall_pressure_force_N"][0]) < 0);
  CHECK(norm(bend["residual_N"]) < 0.1 * norm(bend["wall_pressure_force_N"]));
  // The bend's own share (its section and the recovery in the leg after it) against the same
  // correlations: K in 0.2-0.45 again, and its equivalent length K D / f of straight pipe.
  // Crane (TP-410) puts a 90 degree bend of R/D = 1 at K = 20 f_T, 20 D of fully rough pipe;
  // against this smooth pipe's Blasius f = 0.0223 the window is 9-20 D.
  REQUIRE(b["bends"].size() == 1);
  const auto& own = b["bends"][0];
  CHECK(own["name"] == "bend 1");
  CHECK(double(own["loss_coefficient"]) > 0.2);
  CHECK(double(own["loss_coefficient"]) < 0.45);
  CHECK(double(own["equivalent_length_D"]) ==
        doctest::Approx(double(own["loss_coefficient"]) / (0.316 * std::pow(40493.0, -0.25)))
            .epsilon(1e-3));
  MESSAGE("bend 1: K = " << double(own["loss_coefficient"]) << ", "
                         << double(own["equivalent_length_D"]) << " D");

  // The pressure breakdown per piece (docs/outputs.md, "Pressure breakdown"): gas only, no
  // solids part.
  const auto& pb = result.summary["pressure_breakdown"];
  REQUIRE(pb["pieces"].size() == 3);
  CHECK(pb["includes_solids"] == false);
  CHECK(pb["pieces"][0]["solids_Pa"].is_null());
  const auto& in = pb["pieces"][0];
  const auto& bend_piece = pb["pieces"][1];
  const auto& out = pb["pieces"][2];
  CHECK(out["piece"] == "outlet leg");
  // the inlet leg's balance along the flow closes (friction + momentum = the drop) as its
  // vector balance above: within 2 % of its drop (measured 0.4 %)
  CHECK(std::abs(double(in["rest_Pa"])) < 0.02 * double(in["pressure_drop_Pa"]));
  // the rising leg lifts the gas: rho g L = 1.225 x 9.81 x 1.0 m exactly
  CHECK(double(out["gas_hydrostatic_Pa"]) == doctest::Approx(1.225 * 9.81 * 1.0).epsilon(1e-9));
  // past a bend the skewed profile shears the wall harder than a developed flow: the rising
  // leg's friction lies between Blasius' and 1.5 times it (measured 1.26)
  const double blasius_leg = double(b["blasius_gradient_Pa_m"]) * 1.0;
  CHECK(double(out["gas_wall_friction_Pa"]) > blasius_leg);
  CHECK(double(out["gas_wall_friction_Pa"]) < 1.5 * blasius_leg);
  // a leg's rest is its vector balance's residual along the axis (the turbulent stress across
  // the end planes): the two outputs agree to 1 % (the scalar drop uses the end faces' mean
  // pressures over pi R^2, the vector balance the grid's face areas: 0.1 % apart)
  const double area = M_PI * 0.025 * 0.025;
  CHECK(double(out["rest_Pa"]) ==
        doctest::Approx(double(b["sections"][2]["residual_N"][2]) / area).epsilon(0.01));
  // the bend's rest is its form loss: positive, and part of its whole excess loss (K q)
  CHECK(double(bend_piece["rest_Pa"]) > 0);
  CHECK(double(bend_piece["rest_Pa"]) < double(own["excess_loss_Pa"]));
  // pressure_along_pipe.csv: its cross-section means between the stations give the drop of
  // the face means within 2 % (measured 0.15 %)
  std::istringstream csv(test::read_file(options.out_dir + "/pressure_along_pipe.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line == "s_m,pressure_Pa");
  std::vector<double> s_m, p_pa;
  char comma;
  for (double x, y; csv >> x >> comma >> y;) {
    s_m.push_back(x);
    p_pa.push_back(y);
  }
  REQUIRE(s_m.size() > 100);
  const auto at = [&](double x) { // linear interpolation
    std::size_t k = 1;
    while (k + 1 < s_m.size() && s_m[k] < x)
      ++k;
    const double w = (x - s_m[k - 1]) / (s_m[k] - s_m[k - 1]);
    return p_pa[k - 1] + w * (p_pa[k] - p_pa[k - 1]);
  };
  const double length = 0.5 + 0.05 * M_PI / 2 + 1.0;
  CHECK(at(0.05) - at(length - 0.05) == doctest::Approx(dp).epsilon(0.02));
  CHECK(test::read_file(options.out_dir + "/pressure_sections.csv").rfind("piece,s_begin_m,", 0) ==
        0);
}

TEST_CASE("gas scene with particles: the gas step and its DEM sub-steps share one clock") {
  // The short H-V pipe with its particle inlet and a gas phase: gas.dt / dem.dt = 100 DEM
  // sub-steps per gas step; 10 ms = 20 gas steps and 2000 DEM steps, clock at 0.01 s.
  Simulation sim(test::scene(
      "tests/scenes/pipe_inlet.toml",
      {"gas.model=simplified", "gas.inlet_velocity=11.9", "gas.dt=5e-4", "scene.duration=0.01"}));
  CHECK(sim.info().gas);
  CHECK(sim.info().dem);
  CHECK(sim.info().dem_steps_per_gas_step == 100);
  RunOptions options;
  options.progress = false;
  const RunResult result = run(sim, options);
  REQUIRE(result.completed);
  const auto& gas = result.summary["gas"];
  CHECK(gas["steps"] == 20);
  CHECK(gas["dem_steps_per_gas_step"] == 100);
  CHECK(sim.world().get<DemClock>().step == 2000);
  CHECK(sim.world().get<GasClock>().step == 20);
  CHECK(result.simulated_time == doctest::Approx(0.01).epsilon(1e-9));
  CHECK(double(gas["mass_imbalance_max"]) < 1e-3);
  CHECK(int(result.summary["particles"]["inserted"]) > 0);
  CHECK(gas.contains("limiters"));
  CHECK(gas.contains("loss_breakdown"));
  // the phases are coupled: one closed interval per gas step, the gas received what the
  // particles owed it (to round-off), and the particles felt the gas
  const auto& coupling = result.summary["coupling"];
  REQUIRE(coupling.is_object());
  CHECK(sim.world().get<CouplingReport>().time.size() == 20);
  CHECK(double(coupling["exchange_mismatch_relative"]) < 1e-12);
  // every 10th DEM step refreshes, once particles are in the pipe (the first step has none)
  CHECK(int(coupling["refreshes"]) <= 2000 / 10);
  CHECK(int(coupling["refreshes"]) >= 2000 / 10 - 5);
  double felt = 0;
  for (std::size_t p = 0; p < sim.world().get<ParticleState>().size(); ++p)
    felt = std::max(felt, sim.world().get<FluidForces>().force.get(p).norm());
  CHECK(felt > 0);
}
