// SPDX-License-Identifier: MIT
// The law of the wall (Launder & Spalding 1974): u+ = y+ below y+ = 11.225, u+ = ln(E y+)/kappa
// above. Used by the wall cells' turbulence, the wall shear on cut faces and (coupling) the
// gas speed at a particle inside the first cell off the wall.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace elbow::wall_law {

inline constexpr double kappa = 0.41;
inline constexpr double E = 9.8;
inline constexpr double yplus_lam = 11.225; // where the linear and log laws meet
inline constexpr double log_floor = 1.01;   // E y+ floor inside the fixed-point iteration

struct FrictionVelocity {
  double u_tau = 0;
  bool log_floor_bound = false; // E y+ was raised to log_floor
};

// Friction velocity for speed u at wall distance y (kinematic viscosity nu); `guess` (the
// cell's value of the step before) seeds two Newton steps on f(ut) = ut ln(E y ut / nu) -
// kappa u. f is convex and increasing, so Newton never leaves ut > 0; from a guess within
// 10 % two steps leave ~1e-7 of the root (the four fixed-point steps ut = kappa u / ln(E y ut
// / nu) used before left ~1e-4, at twice the logarithms).
inline FrictionVelocity friction_velocity(double u, double y, double nu, double guess) {
  FrictionVelocity r;
  if (!(u > 0) || !(y > 0)) return r;
  const double ut_lam = std::sqrt(nu * u / y);
  if (y * ut_lam / nu < yplus_lam) {
    r.u_tau = ut_lam;
    return r;
  }
  double ut = guess > 0 ? guess : 0.05 * u;
  for (int it = 0; it < 2; ++it) {
    double arg = E * y * ut / nu;
    if (arg < log_floor) {
      arg = log_floor;
      r.log_floor_bound = true;
    }
    const double l = std::log(arg);
    ut -= (ut * l - kappa * u) / (l + 1.0);
  }
  r.u_tau = ut;
  return r;
}

// friction_velocity for n independent walls, the same values bit for bit (the scalar twin
// above is the reference; tests/test_wall_function.cpp compares them). Stage by stage over
// the batch, so that the core overlaps the walls' square roots, divisions and logarithms:
// one wall at a time, each waited for its own chain (~60 ns a face on the 5 mm H-V grid).
// floor_bound[k] = 1 where E y+ was raised to log_floor. `turbulent` is scratch of n bytes.
inline void friction_velocities(std::size_t n, const double* u, const double* y, double nu,
                                const double* guess, double* u_tau, std::uint8_t* floor_bound,
                                std::uint8_t* turbulent) {
  for (std::size_t k = 0; k < n; ++k) {
    const bool valid = u[k] > 0 && y[k] > 0;
    const double ut_lam = valid ? std::sqrt(nu * u[k] / y[k]) : 0.0;
    const bool log_law = valid && !(y[k] * ut_lam / nu < yplus_lam);
    turbulent[k] = log_law;
    floor_bound[k] = 0;
    u_tau[k] = log_law ? (guess[k] > 0 ? guess[k] : 0.05 * u[k]) : ut_lam;
  }
  for (int it = 0; it < 2; ++it)
    for (std::size_t k = 0; k < n; ++k) {
      if (!turbulent[k]) continue;
      const double ut = u_tau[k];
      double arg = E * y[k] * ut / nu;
      if (arg < log_floor) {
        arg = log_floor;
        floor_bound[k] = 1;
      }
      const double l = std::log(arg);
      u_tau[k] = ut - (ut * l - kappa * u[k]) / (l + 1.0);
    }
}

// u_tau from the speed u at wall distance y, converged: Newton on u_tau ln(E y u_tau/nu) =
// kappa u from a fixed start, no history, so the same value for the same input in every
// caller (the wall layer of the coupling, docs/coupling.md). The viscous sublayer
// (y+ < 11.225) gives sqrt(nu u / y).
inline double converged_friction_velocity(double u, double y, double nu) {
  if (!(u > 0) || !(y > 0)) return 0.0;
  const double ut_lam = std::sqrt(nu * u / y);
  if (y * ut_lam / nu < yplus_lam) return ut_lam;
  // f(ut) = ut ln(E y ut / nu) - kappa u is convex and increasing: from ut_lam (below the
  // root) the first step lands above it, and from there Newton falls monotonically
  double ut = ut_lam;
  for (int it = 0; it < 40; ++it) {
    const double l = std::log(E * y * ut / nu);
    const double next = ut - (ut * l - kappa * u) / (l + 1.0);
    if (std::abs(next - ut) <= 1e-14 * ut) {
      ut = next;
      break;
    }
    ut = next;
  }
  return ut;
}

// converged_friction_velocity for n independent points, the same values bit for bit (each
// point runs its own Newton sequence and stops at its own convergence), the points' steps
// side by side. `running` is scratch of n bytes.
inline void converged_friction_velocities(std::size_t n, const double* u, const double* y,
                                          double nu, double* u_tau, std::uint8_t* running) {
  std::size_t left = 0;
  for (std::size_t k = 0; k < n; ++k) {
    running[k] = 0;
    u_tau[k] = 0.0;
    if (!(u[k] > 0) || !(y[k] > 0)) continue;
    const double ut_lam = std::sqrt(nu * u[k] / y[k]);
    u_tau[k] = ut_lam;
    if (y[k] * ut_lam / nu < yplus_lam) continue;
    running[k] = 1;
    ++left;
  }
  for (int it = 0; it < 40 && left > 0; ++it)
    for (std::size_t k = 0; k < n; ++k) {
      if (!running[k]) continue;
      const double ut = u_tau[k];
      const double l = std::log(E * y[k] * ut / nu);
      const double next = ut - (ut * l - kappa * u[k]) / (l + 1.0);
      u_tau[k] = next;
      if (std::abs(next - ut) <= 1e-14 * ut) {
        running[k] = 0;
        --left;
      }
    }
}

// Mean-flow speed at wall distance y for friction velocity u_tau (the profile itself).
inline double speed_at(double y, double u_tau, double nu) {
  if (!(u_tau > 0) || !(y > 0)) return 0.0;
  const double yp = y * u_tau / nu;
  return u_tau * (yp < yplus_lam ? yp : std::log(E * yp) / kappa);
}

} // namespace elbow::wall_law
