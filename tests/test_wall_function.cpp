// SPDX-License-Identifier: MIT
// The law of the wall's friction velocity (systems/gas/wall_function.hpp, docs/gas.md): the
// batched kernel the predictor uses against its scalar twin, bit for bit, and the scalar's
// two Newton steps against an independent root of the log law.
#include "components/pipe_geometry.hpp"
#include "engine/core/gas_stage.hpp"
#include "support.hpp"
#include "systems/gas/wall_function.hpp"
#include "systems/gas/wall_stress.hpp"
#include <cmath>
#include <cstdint>
#include <cstring>
#include <doctest/doctest.h>
#include <limits>
#include <random>
#include <vector>

using namespace elbow;

namespace {

constexpr double nu_air = 1.5e-5; // m^2/s, the bend scenes' gas

// u_tau ln(E y u_tau / nu) = kappa u by bisection: no Newton, no guess (the reference).
double log_law_root(double u, double y, double nu) {
  double lo = 1e-9, hi = u; // f(lo) < 0 < f(hi) for E y u / nu > e
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid * std::log(wall_law::E * y * mid / nu) - wall_law::kappa * u < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

TEST_CASE("wall function: the batched friction velocities are the scalar's, bit for bit") {
  // Realistic faces (speeds 0.1-25 m/s, 0.01-5 mm off the wall, guesses 0.5-1.5x the root,
  // so both Newton steps matter) and every branch: at rest, negative, not finite, zero
  // distance, the viscous sublayer, the log floor (a guess far below the root), no guess.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(0.1, 25.0), dist(1e-5, 5e-3), spread(0.5, 1.5);
  std::vector<double> u, y, guess;
  for (int k = 0; k < 3000; ++k) {
    u.push_back(speed(rng));
    y.push_back(dist(rng));
    guess.push_back(spread(rng) * 0.05 * u.back());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double edge_u[] = {0.0, -3.0, nan, 10.0, 10.0, 0.2, 15.0, 15.0, 15.0, inf};
  const double edge_y[] = {1e-3, 1e-3, 1e-3, 0.0, nan, 1e-5, 2e-3, 2e-3, 2e-3, 1e-3};
  const double edge_g[] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 1e-9, 0.0, -1.0, 0.5};
  for (int k = 0; k < 10; ++k) {
    u.push_back(edge_u[k]);
    y.push_back(edge_y[k]);
    guess.push_back(edge_g[k]);
  }
  const std::size_t n = u.size();
  std::vector<double> u_tau(n);
  std::vector<std::uint8_t> floor_bound(n), scratch(n);
  wall_law::friction_velocities(n, u.data(), y.data(), nu_air, guess.data(), u_tau.data(),
                                floor_bound.data(), scratch.data());
  int laminar = 0, floored = 0, mismatched = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const wall_law::FrictionVelocity s = wall_law::friction_velocity(u[k], y[k], nu_air, guess[k]);
    if (!same_bits(s.u_tau, u_tau[k]) || s.log_floor_bound != bool(floor_bound[k])) ++mismatched;
    if (u[k] > 0 && y[k] > 0 && std::isfinite(u[k]) &&
        y[k] * std::sqrt(nu_air * u[k] / y[k]) / nu_air < wall_law::yplus_lam)
      ++laminar;
    floored += s.log_floor_bound;
  }
  CHECK(mismatched == 0);
  CHECK(laminar > 10); // the sublayer branch is exercised
  CHECK(floored >= 1); // and the floor
}

TEST_CASE("wall function: the batched converged friction velocities are the scalar's, bit for "
          "bit") {
  // The coupling's wall layer (docs/coupling.md): speeds 0.01-25 m/s at its reference distance
  // (1.5 cells, 7.5 mm) and closer, so that the iteration counts differ from point to point,
  // with the sublayer and the invalid inputs mixed in.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> speed(0.01, 25.0), dist(1e-6, 7.5e-3);
  std::vector<double> u, y;
  for (int k = 0; k < 3000; ++k) {
    u.push_back(speed(rng));
    y.push_back(dist(rng));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan}) {
    u.push_back(bad), y.push_back(5e-3);
    u.push_back(10.0), y.push_back(bad);
  }
  const std::size_t n = u.size();
  std::vector<double> u_tau(n);
  std::vector<std::uint8_t> scratch(n);
  wall_law::converged_friction_velocities(n, u.data(), y.data(), nu_air, u_tau.data(),
                                          scratch.data());
  int mismatched = 0, laminar = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!same_bits(wall_law::converged_friction_velocity(u[k], y[k], nu_air), u_tau[k]))
      ++mismatched;
    laminar += u[k] > 0 && y[k] > 0 && y[k] * u_tau[k] / nu_air < wall_law::yplus_lam;
  }
  CHECK(mismatched == 0);
  CHECK(laminar > 10);
}

TEST_CASE("wall function: two Newton steps from a guess within 10 % land on the log law's root") {
  // The header's claim (~1e-7 of the root): against bisection, 1e-6 relative leaves an order
  // of margin; 5-25 m/s at 1-5 mm is the bend scenes' first-cell range (y+ ~25-2000).
  double worst = 0;
  for (double u : {5.0, 10.0, 16.0, 25.0})
    for (double y : {1e-3, 2.5e-3, 5e-3})
      for (double off : {0.9, 1.1}) {
        const double root = log_law_root(u, y, nu_air);
        REQUIRE(y * root / nu_air > wall_law::yplus_lam);
        const double ut = wall_law::friction_velocity(u, y, nu_air, off * root).u_tau;
        worst = std::max(worst, std::abs(ut - root) / root);
        CHECK(std::abs(wall_law::converged_friction_velocity(u, y, nu_air) - root) <= 1e-12 * root);
      }
  CHECK(worst < 1e-6);
}

TEST_CASE("wall function: the predictor's batched wall-stress coefficients are face_wall_stress's, "
          "bit for bit, on the solver's own flow") {
  // The shortened H-V bend (0.1 m in, 0.3 m out) after 0.1 s from a developed inlet: every wall
  // face of every component, chunk by chunk as the predictor takes them.
  const PipeSystem pipe = build_single_bend_pipe(0.05, 0.1, 0.05, 0.3);
  const GasSolverSettings s = test::developed_inlet_gas();
  GasRig gas(pipe, s);
  gas.steps(200);
  const FluidGrid& g = gas.grid();
  const auto& tangential = gas.world().get<GasAdvectingVelocity>().tangential;
  const std::vector<double>& u_tau = gas.turbulence().u_tau;
  const double nu = s.viscosity / s.density;
  std::size_t faces = 0, mismatched = 0;
  std::uint64_t floored = 0, floored_scalar = 0;
  double coefficient[gas::wall_stress_batch];
  for (int a = 0; a < 3; ++a)
    for (std::size_t b = 0; b < g.n_cells; b += gas::wall_stress_batch) {
      const std::size_t e = std::min(g.n_cells, b + gas::wall_stress_batch);
      const std::size_t n = gas::face_wall_stress_coefficients(
          g, gas.velocity().u, tangential, u_tau, nu, a, b, e, coefficient, floored);
      std::size_t k = 0;
      for (std::size_t c = b; c < e; ++c) {
        const std::int32_t wl = g.wall_link[a][c];
        if (!g.active[a][c] || wl < 0) continue;
        const gas::WallStress ws = gas::face_wall_stress(
            g, gas.velocity().u, gas::face_other_velocity(tangential, a, c), u_tau, nu, a, c, wl);
        floored_scalar += ws.log_floor_bound;
        if (k >= n || !same_bits(ws.coefficient, coefficient[k])) ++mismatched;
        ++k;
      }
      if (k != n) ++mismatched;
      faces += k;
    }
  CHECK(mismatched == 0);
  CHECK(floored == floored_scalar);
  CHECK(faces > 5000); // the bend's wall faces, all three components
}
