// SPDX-License-Identifier: MIT
// Conveying limits (docs/outputs.md, "Conveying limits"): the terminal velocity against the
// closed forms of its two regimes, the regime classifier on made-up holdup records (one per
// regime), and a rising leg that chokes, end to end.
#include "engine/run/flow_regime.hpp"
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "systems/coupling/drag.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <functional>
#include <numbers>

using namespace elbow;

namespace {

constexpr double g = 9.81;

// A world with the H-V pipe (leg, bend up, rising leg) fed 4,730 pellets per s (31.1 kg/(m^2 s)
// of 2.8 mm, 1123 kg/m^3), gas at U, and a holdup record of 2 s sampled every 5 ms from
// held(piece, t), settled(piece, t) and the outlet's rate.
std::unique_ptr<World> world_with(double U, const std::function<double(int, double)>& held,
                                  const std::function<double(int, double)>& settled,
                                  double outlet_share) {
  auto w = std::make_unique<World>();
  w->get<Walls>().pipe = build_single_bend_pipe(0.05, 0.5, 0.05, 1.0);
  Inlet& inlet = w->get<Inlet>();
  inlet.enabled = true;
  inlet.sizes = single_size(0.0028);
  inlet.density = 1123.0;
  w->get<GasSolverSettings>().inlet_velocity = U;
  w->get<DemSettings>().gravity = Vec3(0, 0, -g);
  LineHoldup& h = w->get<LineHoldup>();
  h.segments = 3;
  h.settled_speed = 0.2 * U;
  const double rate = 4730.0;
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.005 * k;
    h.time.push_back(t);
    for (int j = 0; j < 3; ++j) {
      h.held.push_back(held(j, t));
      h.settled.push_back(settled(j, t));
    }
    h.inserted.push_back(rate * t);
    h.removed_outlet.push_back(outlet_share * rate * t);
  }
  return w;
}

std::string regime(const World& w, std::vector<std::string>& warnings) {
  return conveying_json(w, 1.0, warnings)["flow_regime"].get<std::string>();
}

bool any_has(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines)
    if (l.find(part) != std::string::npos) return true;
  return false;
}

} // namespace

TEST_CASE("terminal velocity: Newton's regime for the paper's pellets, Stokes' for dust") {
  const GasProperties air{1.225, 1.8e-5};
  // 2.8 mm, 1123 kg/m^3: Re ~ 1,700 > 1,000, where Schiller-Naumann is C_D = 0.44 exactly
  const double d = 0.0028, rho = 1123.0;
  const double newton = std::sqrt(4.0 * g * d * (rho - air.density) / (3.0 * 0.44 * air.density));
  CHECK(terminal_velocity(DragLaw::schiller_naumann, air, d, rho, g) ==
        doctest::Approx(newton).epsilon(1e-9));
  CHECK(newton == doctest::Approx(8.73).epsilon(1e-3));
  // 20 um: Re ~ 0.03 < 0.5, where C_D Re = 24: v = (rho_p - rho_g) g d^2 / (18 mu)
  const double s = 20e-6;
  CHECK(terminal_velocity(DragLaw::schiller_naumann, air, s, rho, g) ==
        doctest::Approx((rho - air.density) * g * s * s / (18.0 * air.viscosity)).epsilon(1e-9));
}

TEST_CASE("the regime from the holdup record: dilute, choking, still filling, saltation, "
          "blockage") {
  std::vector<std::string> said;
  auto none = [](int, double) { return 0.0; };
  // steady: each piece holds a constant number, a little noise
  auto steady = [](int j, double t) { return 600.0 + 100 * j + 5.0 * std::sin(40 * t); };
  CHECK(regime(*world_with(11.9, steady, none, 1.0), said) == "dilute");
  CHECK(said.empty());
  // gas at 6 m/s, below the 8.7 m/s terminal velocity: the rising leg (piece 2) fills at
  // the inlet's rate and nothing leaves
  auto rising_fills = [&](int j, double t) { return steady(j, t) + (j == 2 ? 4730.0 * t : 0.0); };
  said.clear();
  CHECK(regime(*world_with(6.0, rising_fills, none, 0.0), said) == "choking");
  CHECK(any_has(said, "choking in outlet leg (rising): the gas at 6 m/s is below the particles' "
                      "terminal velocity 8.73 m/s"));
  CHECK(any_has(said, "blockage: the pipe keeps 100 % of the particles that enter"));
  // the same growth at 15 m/s, above the terminal velocity: blockage, not choking
  said.clear();
  CHECK(regime(*world_with(15.0, rising_fills, none, 0.0), said) == "blockage");
  // a start-up: the holdup approaches its level (growth slowing): not steady, no limit
  auto approach = [](int j, double t) { return (1000.0 + 200 * j) * (1.0 - std::exp(-t)); };
  said.clear();
  CHECK(regime(*world_with(15.0, approach, none, 0.8), said) == "not steady");
  CHECK(any_has(said, "the pipe is still filling"));
  // half the inlet leg's particles rest on its wall: saltation there
  auto layer = [&](int j, double t) { return j == 0 ? 0.5 * steady(j, t) : 0.0; };
  said.clear();
  CHECK(regime(*world_with(9.0, steady, layer, 1.0), said) == "saltation");
  CHECK(any_has(said, "saltation in inlet leg (horizontal): 300 of its 600 particles rest"));
}

TEST_CASE("a rising leg with the gas below the terminal velocity chokes (end to end)") {
  // The short H-V pipe (0.15 m leg, bend up) with a 0.6 m rising leg, pellets fed at 3 m/s
  // and 10 kg/(m^2 s) into gas at 4 m/s: they rise a little, fall back and fill the pipe.
  Simulation sim(test::scene("tests/scenes/pipe_inlet.toml",
                             {"gas.model=\"simplified\"", "gas.inlet_velocity=4.0", "gas.dt=5e-4",
                              "scene.duration=0.3", "geometry.segment[2].length=0.6",
                              "inlet.velocity=3.0", "inlet.mass_flux=10.0"}));
  RunOptions options;
  options.progress = false;
  const RunResult result = run(sim, options);
  REQUIRE(result.completed);
  const auto& s = result.summary;
  CHECK(s["flow_regime"] == "choking");
  CHECK(s["conveying"]["pieces"][2]["finding"] == "choking");
  CHECK(s["conveying"]["terminal_velocity_m_s"].get<double>() ==
        doctest::Approx(8.73).epsilon(1e-3));
}
