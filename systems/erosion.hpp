// SPDX-License-Identifier: MIT
// Erosion of a ductile wall by one particle impact (docs/outputs.md, "Wall wear"): pure
// functions of the particle's mass, diameter, speed |v| and impact angle alpha (rad, between
// the velocity and the wall surface). Each returns the wall volume removed, m^3.
#pragma once
#include <algorithm>
#include <cmath>

namespace elbow::erosion {

// Finnie (1960), cutting wear of ductile metals, with Finnie's K = 2 (vertical to horizontal
// force on the particle) and psi = 2 (contact length to cut depth): Q = m V^2 f(alpha) / (4 p),
// f = sin 2a - 3 sin^2 a up to tan a = 1/3, cos^2 a / 3 beyond (continuous there, with its
// maximum at tan 2a = 2/3, a = 16.85 degrees, and f(90 degrees) = 0). p: the wall's plastic
// flow stress, Pa.
inline double finnie_angle_function(double alpha) {
  const double s = std::sin(alpha), c = std::cos(alpha);
  if (s <= c / 3.0) return 2.0 * s * c - 3.0 * s * s;
  return c * c / 3.0;
}
inline double finnie_volume(double mass, double speed, double alpha, double flow_stress) {
  return mass * speed * speed * finnie_angle_function(alpha) / (4.0 * flow_stress);
}

// Oka et al. (2005), constants for SiO2 erodent as tabulated in EDEM's documentation of the
// model: E(alpha) = g(alpha) E90 in mm^3 of wall per kg of particles, with
//   g(alpha) = sin(a)^n1 (1 + Hv (1 - sin a))^n2, n1 = 0.71 Hv^0.14, n2 = 2.4 Hv^-0.94,
//   E90 = 65 W^k1 (V / 104 m/s)^k2 (D / 326 um)^0.19, k1 = -0.12, k2 = 2.3 Hv^0.038,
// Hv the wall's Vickers hardness in GPa (carbon steel 0.54-1.18) and W the lumped hardness
// constant (carbon steel 3, stainless steel 10). g(90 degrees) = 1.
inline double oka_angle_function(double alpha, double hardness) {
  const double s = std::clamp(std::sin(alpha), 0.0, 1.0);
  const double n1 = 0.71 * std::pow(hardness, 0.14), n2 = 2.4 * std::pow(hardness, -0.94);
  return std::pow(s, n1) * std::pow(1.0 + hardness * (1.0 - s), n2);
}
inline double oka_volume(double mass, double diameter, double speed, double alpha, double hardness,
                         double wear_constant) {
  const double k2 = 2.3 * std::pow(hardness, 0.038);
  const double e90 = 65.0 * std::pow(wear_constant, -0.12) * std::pow(speed / 104.0, k2) *
                     std::pow(diameter / 326e-6, 0.19); // mm^3 / kg
  return 1e-9 * mass * e90 * oka_angle_function(alpha, hardness);
}

} // namespace elbow::erosion
