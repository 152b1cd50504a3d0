// SPDX-License-Identifier: MIT
// The standard k-epsilon model (Launder & Spalding 1974) as pure per-cell kernels: its
// constants, the eddy viscosity, the wall-cell values of the equilibrium log layer and the
// inlet values (docs/gas.md, "k-epsilon").
#pragma once
#include "systems/gas/wall_function.hpp"
#include <algorithm>
#include <cmath>

namespace elbow::k_epsilon {

inline constexpr double C_mu = 0.09;
inline constexpr double C1 = 1.44;
inline constexpr double C2 = 1.92;
inline constexpr double sigma_k = 1.0;
inline constexpr double sigma_epsilon = 1.3;

// Floors, relative to the reference velocity U and pipe radius R: k >= 1e-10 U^2 and epsilon
// >= C_mu^3/4 k_min^3/2 / R (the dissipation of the floor energy at the largest eddy size).
// Counted when they bind (GasLimiterCounts::k_floor / epsilon_floor).
inline double k_floor(double U) {
  return 1e-10 * U * U;
}
inline double epsilon_floor(double U, double R) {
  const double k = k_floor(U);
  return std::pow(C_mu, 0.75) * k * std::sqrt(k) / R;
}

// nu_t = C_mu k^2 / epsilon.
inline double eddy_viscosity(double k, double epsilon) {
  return C_mu * k * k / epsilon;
}

// The log layer in equilibrium (production = dissipation) at wall distance y for friction
// velocity u_tau: k = u_tau^2 / sqrt(C_mu), epsilon = u_tau^3 / (kappa y). The wall cells take
// these (docs/gas.md): then C_mu k^2 / epsilon = kappa u_tau y, the wall cells' nu_t.
inline double wall_k(double u_tau) {
  return u_tau * u_tau / std::sqrt(C_mu);
}
inline double wall_epsilon(double u_tau, double y) {
  return u_tau * u_tau * u_tau / (wall_law::kappa * y);
}

// Inlet: k = 1.5 (I U)^2 from the turbulence intensity I, epsilon = C_mu^3/4 k^3/2 / l from
// the length scale l (OpenFOAM's turbulentIntensityKineticEnergyInlet and
// turbulentMixingLengthDissipationRateInlet).
inline double inlet_k(double U, double intensity) {
  const double u = intensity * U;
  return 1.5 * u * u;
}
inline double inlet_epsilon(double k, double length_scale) {
  return std::pow(C_mu, 0.75) * k * std::sqrt(k) / length_scale;
}

} // namespace elbow::k_epsilon
