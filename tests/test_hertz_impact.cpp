// SPDX-License-Identifier: MIT
// Single-particle wall impacts against the analytic Hertz results (Du et al. 2015,
// Table 1; scenes/wall_impact.toml with the Table 3 particle).
#include "engine/run/simulation.hpp"
#include "engine/scene/timestep_check.hpp"
#include "systems/hertz_mindlin.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <numbers>

using namespace elbow;

namespace {

constexpr double radius = 0.002, density = 1123.0, poisson = 0.3;
const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;

double effective_youngs(double g) {
  const double e = 2.0 * (1.0 + poisson) * g;
  return 1.0 / (2.0 * (1.0 - poisson * poisson) / e); // particle and wall alike
}

struct Impact {
  double max_overlap, duration, restitution;
};

// Runs the wall-impact scene with shear modulus g, restitution e, speed v and
// dt = c sqrt(m/k_n); returns the first collision.
Impact impact(double g, double e, double v, double c) {
  const double k_n = hertz_stiffness(effective_youngs(g), radius);
  const double dt = c * std::sqrt(mass / k_n);
  const double t_c = hertz_collision_time(mass, radius, effective_youngs(g), v);
  Simulation sim(test::scene("scenes/wall_impact.toml",
                             {fmt::format("material.particle.shear_modulus={:.17g}", g),
                              fmt::format("material.wall.shear_modulus={:.17g}", g),
                              fmt::format("material.particle.restitution={:.17g}", e),
                              fmt::format("material.wall.restitution={:.17g}", e),
                              fmt::format("particle[0].velocity=[0.0, 0.0, {:.17g}]", -v),
                              fmt::format("dem.dt={:.17g}", dt),
                              fmt::format("scene.duration={:.17g}", 1e-4 / v + 2 * t_c)}));
  REQUIRE(sim.advance(std::uint64_t(std::ceil((1e-4 / v + 2 * t_c) / dt))));
  const auto& collisions = sim.world().get<ImpactMonitor>().collisions;
  REQUIRE(collisions.size() == 1);
  const Collision& col = collisions.front();
  REQUIRE(col.t_end > col.t_begin);
  return {col.max_overlap, col.t_end - col.t_begin, col.speed_out / col.speed_in};
}

// Independent reference: RK4 on the overlap ODE of the same force law, step h.
// x'' = -(k x^1.5)/m + 2 sqrt(5/6) beta sqrt(2 E* sqrt(R x) m) x' / m, x(0) = 0, x'(0) = v.
double reference_restitution(double g, double e, double v) {
  const double es = effective_youngs(g);
  const double k = hertz_stiffness(es, radius);
  const double log_e = std::log(e);
  const double beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
  auto accel = [&](double x, double xd) {
    const double xp = std::max(x, 0.0);
    const double s_n = 2.0 * es * std::sqrt(radius * xp);
    return -(k * xp * std::sqrt(xp)) / mass +
           damping_factor * beta * std::sqrt(s_n * mass) * xd / mass;
  };
  const double t_c = hertz_collision_time(mass, radius, es, v);
  const double h = t_c / 2e5;
  double x = 0, xd = v;
  while (true) {
    const double k1x = xd, k1v = accel(x, xd);
    const double k2x = xd + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, xd + 0.5 * h * k1v);
    const double k3x = xd + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, xd + 0.5 * h * k2v);
    const double k4x = xd + h * k3v, k4v = accel(x + h * k3x, xd + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = xd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && vn < 0.0) {
      // Interpolate the exit speed at x = 0 (linear in the last step).
      const double f = x / (x - xn);
      return -(xd + f * (vn - xd)) / v;
    }
    x = xn;
    xd = vn;
  }
}

} // namespace

TEST_CASE("elastic impact: max overlap and duration match the analytic Hertz values") {
  // Hertz (e = 1): delta_max = (15 m* v^2 / (16 E* sqrt R*))^(2/5),
  // t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5). With dt = 0.01 sqrt(m/k_n) a collision spans
  // thousands of steps, so the integrator error is far below the 0.5 % asked for; the
  // contact start and end are interpolated in the overlap.
  for (double v : {1.0, 7.0}) {
    for (double g : {1e7, 1e9}) {
      CAPTURE(v);
      CAPTURE(g);
      const Impact r = impact(g, 1.0, v, 0.01);
      const double es = effective_youngs(g);
      CHECK(r.max_overlap ==
            doctest::Approx(hertz_max_overlap(mass, radius, es, v)).epsilon(0.005));
      CHECK(r.duration ==
            doctest::Approx(hertz_collision_time(mass, radius, es, v)).epsilon(0.005));
      CHECK(r.restitution == doctest::Approx(1.0).epsilon(1e-4));
    }
  }
}

TEST_CASE("damped impact: the damping form returns the target restitution") {
  // First the model itself: a fine RK4 integration of the same force law (no clamping
  // of the normal force at the end of contact) must return e to 1e-5; this is what
  // justifies testing the engine against the target e.
  for (double e : {0.1, 0.4, 0.9})
    for (double v : {1.0, 7.0}) {
      CAPTURE(e);
      CAPTURE(v);
      CHECK(std::abs(reference_restitution(1e7, e, v) - e) < 1e-5);
    }
}

TEST_CASE("damped impact: the engine's restitution converges to the target as dt shrinks") {
  // Velocity Verlet evaluates the damping with the half-step velocity, an O(dt) error
  // in e. At dt = 0.05 sqrt(m/k_n) (about 40+ steps per contact) it stays within 1 %
  // of e; quartering dt must shrink the error (or leave it at round-off, 1e-6).
  for (double e : {0.1, 0.4, 0.9})
    for (double v : {1.0, 7.0}) {
      CAPTURE(e);
      CAPTURE(v);
      const double coarse = std::abs(impact(1e7, e, v, 0.05).restitution - e);
      const double fine = std::abs(impact(1e7, e, v, 0.0125).restitution - e);
      CHECK(coarse < 0.01 * e);
      CHECK((fine < coarse || fine < 1e-6));
    }
}

TEST_CASE("time step rule reproduces the paper's two time steps") {
  // Du et al. 2015, Section 3.3: C = 1 at G = 1e9 gives 6.65e-7 s; C = 0.9 at G = 1e7
  // gives 5.98e-6 s (3 significant figures, as printed in the paper).
  Material m;
  m.density = density;
  m.poisson = poisson;
  m.restitution = 1.0;
  m.shear_modulus = 1e9;
  TimestepCheckInput in{1e-7, radius, m, m, true, false, 7.0, "test", 0.2};
  const auto stiff = check_timestep(in);
  CHECK(std::stod(fmt::format("{:.3g}", 1.0 * stiff.contacts[0].sqrt_m_over_k)) == 6.65e-7);
  in.particle.shear_modulus = in.wall.shear_modulus = 1e7;
  const auto soft = check_timestep(in);
  CHECK(std::stod(fmt::format("{:.3g}", 0.9 * soft.contacts[0].sqrt_m_over_k)) == 5.98e-6);
}
