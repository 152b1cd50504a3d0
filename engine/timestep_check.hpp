// SPDX-License-Identifier: MIT
// Time-step assessment of a scene (`elbow check`): the paper's rule dt = C sqrt(m/k_n)
// (Du et al. 2015, eqs. 9 and 14), the Rayleigh step, and the Hertz collision time.
#pragma once
#include "components/materials.hpp"
#include <string>
#include <vector>

namespace elbow {

// Largest C with energy error < 0.05 % in Elbow's own 500-collision test at G = 1e7 and
// 1e9 (see README, `elbow study timestep`); the paper finds 0.9 and 1.
inline constexpr double accepted_time_step_fraction = 0.9;
// Fewer steps than this per collision cannot resolve a contact.
inline constexpr double min_steps_per_collision = 10.0;
// Below this many steps per collision a warning is given.
inline constexpr double warn_steps_per_collision = 20.0;

struct ContactTimescales {
  std::string pair;          // "particle-wall", "particle-particle"
  double stiffness = 0;      // k_n = (4/3) E* sqrt(R*), N/m^1.5
  double sqrt_m_over_k = 0;  // sqrt(m_i / k_n) (paper eq. 14 with C = 1)
  double collision_time = 0; // elastic Hertz: 2.868 (m*^2 / (R* E*^2 v))^(1/5), s
};

struct TimestepReport {
  double dt = 0, impact_speed = 0;
  double rayleigh = 0; // pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
  std::vector<ContactTimescales> contacts;
  double fraction = 0;            // C = dt / min sqrt(m/k_n)
  double steps_per_collision = 0; // min collision time / dt
  std::string verdict;            // "ok", "warning", "unstable"
  std::string reason;
  double recommended_dt = 0;
  std::string text() const;
};

// radius: smallest particle radius; walls/pairs: which contacts the scene has.
TimestepReport check_timestep(double dt, double radius, const Material& particle,
                              const Material& wall, bool walls, bool pairs, double impact_speed);

// Hertz elastic impact (e = 1) closed forms.
double hertz_max_overlap(double m_eff, double r_eff, double e_eff, double speed);
double hertz_collision_time(double m_eff, double r_eff, double e_eff, double speed);

} // namespace elbow
