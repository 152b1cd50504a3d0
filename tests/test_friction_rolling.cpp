// SPDX-License-Identifier: MIT
// Sliding and rolling of a sphere on a flat wall under gravity, against rigid-body
// mechanics: while sliding a = -mu_s g; rolling without slip starts at v = 5/7 v0;
// a rolling sphere under a constant directional torque decelerates at 5/7 mu_r g.
#include "engine/run/simulation.hpp"
#include "systems/hertz_mindlin.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>

using namespace elbow;

namespace {

constexpr double g = 9.81, radius = 0.002;

// Sphere resting on the floor at its static Hertz overlap (no bounce to settle).
Simulation make_sliding(double v0, double omega0, double mu_s, double mu_r, double dt) {
  const double density = 1123.0, shear = 1e7, nu = 0.3;
  const double mass = density * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
  const double e_star = 1.0 / (2.0 * (1.0 - nu * nu) / (2.0 * (1.0 + nu) * shear));
  const double overlap = std::pow(mass * g / hertz_stiffness(e_star, radius), 2.0 / 3.0);
  return Simulation(
      test::scene("tests/scenes/sliding.toml",
                  {fmt::format("particle[0].position=[0.0, 0.0, {:.17g}]", radius - overlap),
                   fmt::format("particle[0].velocity=[{:.17g}, 0.0, 0.0]", v0),
                   fmt::format("particle[0].angular_velocity=[0.0, {:.17g}, 0.0]", omega0),
                   fmt::format("material.particle.friction={:.17g}", mu_s),
                   fmt::format("material.wall.friction={:.17g}", mu_s),
                   fmt::format("material.particle.rolling_friction={:.17g}", mu_r),
                   fmt::format("material.wall.rolling_friction={:.17g}", mu_r),
                   fmt::format("dem.dt={:.17g}", dt)}));
}

double vx(const Simulation& s) {
  return s.world().get<ParticleState>().velocity.x[0];
}

} // namespace

TEST_CASE("a sphere launched sliding decelerates at mu_s g and then rolls at 5/7 v0") {
  // Coulomb sliding: a = -mu g until v - w R = 0 at t* = 2 v0 / (7 mu g), then
  // v = 5/7 v0 (angular momentum about the contact point is conserved). 1 %: the Hertz
  // contact adds small normal oscillations and the tangential spring a short transient.
  const double v0 = 1.0, mu = 0.3, dt = 2e-6;
  Simulation sim = make_sliding(v0, 0.0, mu, 0.0, dt);
  const double t_star = 2.0 * v0 / (7.0 * mu * g);
  const auto steps = [&](double t) { return std::uint64_t(std::llround(t / dt)); };
  REQUIRE(sim.advance(steps(0.1 * t_star)));
  const double v_a = vx(sim);
  REQUIRE(sim.advance(steps(0.7 * t_star)));
  const double v_b = vx(sim);
  const double decel = (v_a - v_b) / (0.7 * t_star);
  CHECK(decel == doctest::Approx(mu * g).epsilon(0.01));
  REQUIRE(sim.advance(steps(1.2 * t_star)));
  CHECK(vx(sim) == doctest::Approx(5.0 / 7.0 * v0).epsilon(0.01));
  const double omega = sim.world().get<ParticleState>().angular_velocity.y[0];
  CHECK(omega * radius == doctest::Approx(vx(sim)).epsilon(0.01));
  CHECK(sim.world().get<Diagnostics>().escapes == 0);
}

TEST_CASE("rolling resistance: deceleration of a rolling sphere is 5/7 mu_r g") {
  // Constant directional torque T = -mu_r F_n R w/|w| with rolling without slip:
  // (I/R^2 + m) a = -mu_r m g  =>  a = -(5/7) mu_r g. 2 %: the lever arm of the
  // friction force is R - delta (delta/R ~ 3e-4) and the contact oscillates slightly.
  const double v0 = 0.5, mu_r = 0.05, dt = 2e-6;
  Simulation sim = make_sliding(v0, v0 / radius, 0.3, mu_r, dt);
  const double expected = 5.0 / 7.0 * mu_r * g;
  const double t_stop = v0 / expected;
  REQUIRE(sim.advance(std::uint64_t(0.1 * t_stop / dt)));
  const double v_a = vx(sim);
  REQUIRE(sim.advance(std::uint64_t(0.5 * t_stop / dt)));
  const double v_b = vx(sim);
  CHECK((v_a - v_b) / (0.5 * t_stop) == doctest::Approx(expected).epsilon(0.02));
}

TEST_CASE("rolling friction stops a slow spin without flipping it back and forth") {
  // A constant directional torque larger than what stops the spin in one step is capped
  // at exactly that, so the spin ends at zero and stays there (without the cap it would
  // alternate sign every step with amplitude mu_r F_n R dt / I, ~0.2 rad/s here).
  Simulation sim = make_sliding(0.0, 0.0, 0.3, 0.05, 2e-6);
  sim.world().get<ParticleState>().angular_velocity.set(0, Vec3(0.0, 0.0, 0.05));
  REQUIRE(sim.advance(20000));
  for (int k = 0; k < 5; ++k) {
    REQUIRE(sim.advance(1));
    CHECK(sim.world().get<ParticleState>().angular_velocity.get(0).norm() < 1e-9);
  }
}
