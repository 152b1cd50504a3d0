// SPDX-License-Identifier: MIT
// Hertz-Mindlin contact law with EDEM-style damping (Du et al. 2015, Table 1).
// A pure kernel: scalars and vectors in, force out; systems gather and scatter.
#pragma once
#include "components/materials.hpp"
#include "components/vec3.hpp"
#include "systems/linear_spring_dashpot.hpp"
#include <algorithm>
#include <cmath>

namespace elbow {

inline constexpr double damping_factor = 1.8257418583505538; // 2 sqrt(5/6), Table 1

// Normal "stiffness" of the time-step rule, k_n = (4/3) E* sqrt(R*) (paper eq. 9).
inline double hertz_stiffness(double effective_youngs, double effective_radius) {
  return 4.0 / 3.0 * effective_youngs * std::sqrt(effective_radius);
}

struct ContactGeometry {
  double overlap;          // delta_n > 0
  Vec3 normal;             // unit, from j to i
  Vec3 relative_velocity;  // v_i - v_j at the contact point (incl. rotation)
  double effective_radius; // R*
  double effective_mass;   // m*
};

struct ContactForce {
  Vec3 force;          // on i (j receives -force)
  Vec3 tangential;     // tangential part of `force`
  double normal_force; // signed normal force incl. damping (positive = repulsive)
};

// Advances the tangential displacement `delta_t` (rotated into the current tangent
// plane, then incremented by v_t dt) and returns the contact force on i.
// The normal force is not clamped at zero, so the damping gives the target e exactly.
// The law's normal spring force and the coefficients of its dashpots and tangential spring
// at one contact: f_n = spring_n + damp_n v_n, f_t = -stiff_t delta_t + damp_t v_t.
struct ContactCoefficients {
  double spring_n, damp_n, stiff_t, damp_t;
};
inline ContactCoefficients contact_coefficients(const PairConstants& c, const ContactGeometry& g) {
  if (c.model == ContactModel::linear_spring_dashpot) { // systems/linear_spring_dashpot.hpp
    const double k_n = linear_law::normal_stiffness(c, g.effective_mass, g.effective_radius);
    const double k_t = linear_law::tangential_ratio(c) * k_n;
    return {k_n * g.overlap, 2.0 * c.beta * std::sqrt(k_n * g.effective_mass), k_t,
            2.0 * c.beta * std::sqrt(k_t * g.effective_mass)};
  }
  const double sqrt_rd = std::sqrt(g.effective_radius * g.overlap);
  const double normal_stiffness = 2.0 * c.effective_youngs * sqrt_rd;    // S_n
  const double tangential_stiffness = 8.0 * c.effective_shear * sqrt_rd; // S_t
  // Normal: (4/3) E* sqrt(R*) delta^1.5 plus damping 2 sqrt(5/6) beta sqrt(S_n m*) v_n
  // (beta <= 0, so the damping opposes the normal relative velocity); tangential likewise.
  return {4.0 / 3.0 * c.effective_youngs * sqrt_rd * g.overlap,
          damping_factor * c.beta * std::sqrt(normal_stiffness * g.effective_mass),
          tangential_stiffness,
          damping_factor * c.beta * std::sqrt(tangential_stiffness * g.effective_mass)};
}

inline ContactForce contact_force(const PairConstants& c, const ContactGeometry& g, Vec3& delta_t,
                                  double dt) {
  const Vec3& n = g.normal;
  const ContactCoefficients k = contact_coefficients(c, g);

  const double vn = g.relative_velocity.dot(n);
  const Vec3 vt = g.relative_velocity - vn * n;
  const double fn = k.spring_n + k.damp_n * vn;

  // Tangential history: keep it in the tangent plane (preserving its length), then add v_t dt.
  const double stored = delta_t.norm();
  delta_t -= delta_t.dot(n) * n;
  const double projected = delta_t.norm();
  if (projected > 0.0) delta_t *= stored / projected;
  delta_t += vt * dt;

  Vec3 ft = -k.stiff_t * delta_t + k.damp_t * vt;
  // Coulomb cap on the compressive part only: the damped contact ends in tension, which
  // presses nothing together and so carries no friction (docs/dem.md, contact law).
  const double cap = c.friction * std::max(fn, 0.0);
  const double ft_norm = ft.norm();
  if (ft_norm > cap) {
    // Coulomb: scale to the cap and reset delta_t so the spring alone gives it.
    ft *= ft_norm > 0.0 ? cap / ft_norm : 0.0;
    delta_t = k.stiff_t > 0.0 ? Vec3(-ft / k.stiff_t) : Vec3::Zero();
  }
  return {fn * n + ft, ft, fn};
}

// Magnitude mu_r max(F_n, 0) of the constant directional torque per unit lever (EDEM rolling
// friction), capped at what stops the relative spin within one step: a constant torque
// would otherwise flip a tiny spin back and forth every step. `spin_per_torque` is
// dt * sum(R_k / I_k) over the bodies the torque acts on (one for a wall contact).
inline double rolling_resistance(double rolling_friction, double normal_force, double relative_spin,
                                 double spin_per_torque) {
  if (rolling_friction == 0.0 || relative_spin == 0.0) return 0.0;
  return std::min(rolling_friction * std::max(normal_force, 0.0), relative_spin / spin_per_torque);
}

// Rolling torque on body i: T_i = -k R_i w_rel/|w_rel| (k from rolling_resistance).
inline Vec3 rolling_torque(double k, double radius, const Vec3& relative_angular_velocity) {
  const double w = relative_angular_velocity.norm();
  if (w == 0.0 || k == 0.0) return Vec3::Zero();
  return (-k * radius / w) * relative_angular_velocity;
}

} // namespace elbow
