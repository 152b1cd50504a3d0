// SPDX-License-Identifier: MIT
// The linear spring-dashpot contact law (docs/dem.md, "A second law: linear spring-dashpot"),
// `dem.contact_model = "linear_spring_dashpot"`, as LIGGGHTS' hooke and MercuryDPM's
// linear viscoelastic model offer it. The same materials as Hertz-Mindlin: the normal
// stiffness k_n is the one whose linear spring reaches Hertz's peak overlap at the scene's
// impact speed V (LIGGGHTS' hooke rule), k_n = (16/15) E* sqrt(R*) (15 m* V^2 /
// (16 E* sqrt(R*)))^(1/5); the tangential spring keeps Mindlin's ratio k_t = (4 G*/E*) k_n.
// Each dashpot is 2 beta sqrt(k m*) with beta = ln e / sqrt(ln^2 e + pi^2), which gives the
// restitution e exactly for the unclamped force; friction and rolling as in Hertz-Mindlin.
#pragma once
#include "components/materials.hpp"
#include <cmath>
#include <numbers>

namespace elbow::linear_law {

// k_n for effective mass m and radius r at the characteristic speed v (N/m).
inline double normal_stiffness(const PairConstants& c, double m, double r) {
  const double hertz = c.effective_youngs * std::sqrt(r);
  const double v = c.characteristic_speed;
  return 16.0 / 15.0 * hertz * std::pow(15.0 * m * v * v / (16.0 * hertz), 0.2);
}

inline double tangential_ratio(const PairConstants& c) {
  return c.effective_youngs > 0.0 ? 4.0 * c.effective_shear / c.effective_youngs : 0.0;
}

// Of the damped linear oscillator: the contact lasts pi / omega_d, omega_d = sqrt(k/m)
// sqrt(1 - beta^2); the peak overlap at approach speed v is v / omega_n exp(-zeta phi /
// sqrt(1 - zeta^2)), zeta = -beta, phi = atan(sqrt(1 - zeta^2) / zeta) (v / omega_n when
// elastic).
inline double collision_time(const PairConstants& c, double m, double r) {
  const double k = normal_stiffness(c, m, r);
  return std::numbers::pi / (std::sqrt(k / m) * std::sqrt(1.0 - c.beta * c.beta));
}

inline double max_overlap(const PairConstants& c, double m, double r, double v) {
  const double omega = std::sqrt(normal_stiffness(c, m, r) / m);
  const double zeta = -c.beta, root = std::sqrt(1.0 - zeta * zeta);
  const double decay = zeta > 0.0 ? std::exp(-zeta / root * std::atan(root / zeta)) : 1.0;
  return v / omega * decay;
}

} // namespace elbow::linear_law
