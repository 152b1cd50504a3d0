// SPDX-License-Identifier: MIT
// Time-step assessment of a scene (`elbow check`): the paper's rule dt = C sqrt(m*/k_n)
// (Du et al. 2015, eqs. 9 and 14), the Rayleigh step, the Hertz collision time and the
// elastic Hertz overlap at the largest expected impact speed; and the gas CFL.
#pragma once
#include "components/materials.hpp"
#include <string>
#include <vector>

namespace elbow {

// Largest C with energy error < 0.05 % in Elbow's own 500-collision test at G = 1e7 (at
// 1e9 it is 1.6; see README, `elbow study timestep`); the paper finds 0.9 and 1.
inline constexpr double accepted_time_step_fraction = 0.9;
// Beyond this C the error of the energy test grows past 0.2 % and the step is refused.
inline constexpr double max_time_step_fraction = 2.0;
// Fewer steps than this per collision cannot resolve a contact.
inline constexpr double min_steps_per_collision = 10.0;
// From this many steps per collision up, the 500-collision elastic energy test stays below
// 0.05 % error at G = 1e7 and 1e9 (README). Below it: a note saying what it costs.
inline constexpr double strict_steps_per_collision = 26.0;
// The normal impact speed of gas-carried particles, as a fraction of the bulk gas velocity
// (docs/dem.md, "The impact speed"): calibrated on the worst overlaps of the shipped coupled
// bends, 3 s each, three seeds and both models: 0.110-0.114 of the radius at 11.9 m/s (H-V)
// and 0.127-0.138 at 16 m/s (V-H, H-H), which the elastic Hertz overlap gives at 0.29-0.30
// of the gas velocity; 0.35 leaves ~15 % in speed. (Before: 1.3 x, the gas overspeed at the
// bend's inner wall, predicted 0.35-0.45 of the radius and warned on every run.)
inline constexpr double gas_impact_fraction = 0.35;
// An overlap ratio (of the particle radius) as the percentage of the diameter the paper and
// `elbow study overlap` speak in.
inline double overlap_percent_of_diameter(double ratio_of_radius) {
  return 50.0 * ratio_of_radius;
}

struct ContactTimescales {
  std::string pair;            // "particle-wall", "particle-particle"
  double stiffness = 0;        // k_n = (4/3) E* sqrt(R*), N/m^1.5
  double effective_mass = 0;   // m* (the particle's mass against a wall), kg
  double effective_radius = 0; // R*, m
  double sqrt_m_over_k = 0;    // sqrt(m* / k_n) (paper eq. 14 with C = 1)
  double fraction = 0;         // C = dt / sqrt(m*/k_n)
  double collision_time = 0;   // elastic Hertz: 2.868 (m*^2 / (R* E*^2 v))^(1/5), s
  double steps_per_collision = 0;
  double overlap_ratio = 0; // elastic Hertz max overlap / particle radius at the impact speed
};

struct TimestepCheckInput {
  double dt = 0;
  double radius = 0; // smallest particle radius, m
  Material particle, wall;
  bool walls = true, pairs = false; // which contacts the scene has
  double impact_speed = 0;          // largest expected impact speed, m/s (0: unknown)
  std::string impact_source;        // where that speed comes from (printed)
  double overlap_limit = 0.2;       // dem.overlap_warning
  ContactModel model = ContactModel::hertz_mindlin; // dem.contact_model
};

struct TimestepReport {
  ContactModel model = ContactModel::hertz_mindlin; // whose scales these are
  double dt = 0, impact_speed = 0;
  std::string impact_source;
  double radius = 0;   // m, the particle checked: the smallest (its contacts are the stiffest)
  double rayleigh = 0; // pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
  std::vector<ContactTimescales> contacts;
  double fraction = 0;            // largest C over the contacts
  double steps_per_collision = 0; // fewest steps per collision over the contacts (0: unknown)
  double overlap_ratio = 0;       // largest predicted overlap / radius
  double overlap_limit = 0;
  std::string verdict; // "ok", "warning", "unstable"
  std::string reason;
  std::string note; // the strict bound is not met, and what that costs
  double recommended_dt = 0;
  bool dt_limited = false; // the verdict is the time step's (not the stiffness's)
  std::string text() const;
};

TimestepReport check_timestep(const TimestepCheckInput& in);

// Gas convection: dimensionally split sweeps, each sub-stepped to max_substep_cfl
// (docs/gas.md). The largest face speed is about gas_cfl_overspeed x the bulk inlet
// velocity (measured: max CFL 2.43 at 16 m/s, 5e-4 s, 5 mm in the H-V bend).
inline constexpr double gas_cfl_overspeed = 1.5;
// Above this estimated CFL the gas.dt changes the flow (measured, docs/gas.md): a warning.
inline constexpr double gas_accuracy_cfl = 3.0;

struct GasCflReport {
  double inlet_velocity = 0, dt = 0, cell_size = 0, substep_cfl = 0;
  double cfl = 0; // estimated max CFL of a gas step
  int sweeps = 1; // sub-steps per direction the convection will take
  double accuracy_cfl = 0;
  std::string verdict, reason, note;
  double recommended_dt = 0;
  std::string text() const;
};

GasCflReport check_gas_cfl(double inlet_velocity, double dt, double cell_size, double substep_cfl);

// Hertz elastic impact (e = 1) closed forms.
double hertz_max_overlap(double m_eff, double r_eff, double e_eff, double speed);
double hertz_collision_time(double m_eff, double r_eff, double e_eff, double speed);

// The law's time scales at one contact (pc.model; the linear law's stiffness speed is
// pc.characteristic_speed): the stiffness k_n of the rule dt = C sqrt(m*/k_n), the contact
// time and the peak overlap at approach speed v (elastic for Hertz, damped for the linear
// law, where both are exact).
struct LawScales {
  double stiffness, collision_time, max_overlap;
};
LawScales law_scales(const PairConstants& pc, double m_eff, double r_eff, double speed);

} // namespace elbow
