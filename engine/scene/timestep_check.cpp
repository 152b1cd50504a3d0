// SPDX-License-Identifier: MIT
#include "engine/scene/timestep_check.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/linear_spring_dashpot.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace elbow {

double hertz_max_overlap(double m_eff, double r_eff, double e_eff, double speed) {
  return std::pow(15.0 * m_eff * speed * speed / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
}

double hertz_collision_time(double m_eff, double r_eff, double e_eff, double speed) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * speed), 0.2);
}

LawScales law_scales(const PairConstants& pc, double m_eff, double r_eff, double speed) {
  if (pc.model == ContactModel::linear_spring_dashpot)
    return {linear_law::normal_stiffness(pc, m_eff, r_eff),
            linear_law::collision_time(pc, m_eff, r_eff),
            linear_law::max_overlap(pc, m_eff, r_eff, speed)};
  return {hertz_stiffness(pc.effective_youngs, r_eff),
          speed > 0 ? hertz_collision_time(m_eff, r_eff, pc.effective_youngs, speed) : 0.0,
          speed > 0 ? hertz_max_overlap(m_eff, r_eff, pc.effective_youngs, speed) : 0.0};
}

namespace {
// The shear moduli that bring the elastic overlap `ratio` (of the radius) down to the
// warning limit: delta ~ E*^(-2/5) at a given speed, so both moduli times (ratio/limit)^(5/2).
std::string stiffer_advice(const TimestepCheckInput& in, double ratio) {
  const double k = std::pow(ratio / in.overlap_limit, 2.5);
  return fmt::format(
      "raise both shear moduli {:.3g}x (material.particle.shear_modulus = {:.2g} Pa, "
      "material.wall.shear_modulus = {:.2g} Pa) to meet it",
      k, k * in.particle.shear_modulus, k * in.wall.shear_modulus);
}

// Each contact with its own m* and R*: a pair of equal particles has m* = m/2, R* = R/2.
ContactTimescales contact_timescales(const TimestepCheckInput& in, const char* name,
                                     const Material& other, double r_eff, double m_eff) {
  const double v = in.impact_speed;
  PairConstants pc = mix_materials(in.particle, other);
  pc.model = in.model;
  pc.characteristic_speed = v;
  ContactTimescales c;
  c.pair = name;
  c.effective_mass = m_eff;
  c.effective_radius = r_eff;
  const LawScales law = law_scales(pc, m_eff, r_eff, v);
  c.stiffness = law.stiffness;
  c.sqrt_m_over_k = std::sqrt(m_eff / c.stiffness);
  c.fraction = in.dt / c.sqrt_m_over_k;
  if (v > 0) {
    c.collision_time = law.collision_time;
    c.steps_per_collision = c.collision_time / in.dt;
    c.overlap_ratio = law.max_overlap / in.radius;
  }
  return c;
}

// The verdict and its reason, from the worst contact (fewest steps per collision when the
// impact speed is known, else the largest C).
void set_verdict(const TimestepCheckInput& in, const ContactTimescales& worst, TimestepReport& r) {
  const double v = in.impact_speed;
  const ContactTimescales* wall = in.walls || !in.pairs ? &r.contacts.front() : nullptr;
  const std::string at = fmt::format("at {:g} m/s ({})", v, in.impact_source);
  const char* law = in.model == ContactModel::linear_spring_dashpot ? "linear-spring" : "Hertz";
  if (v > 0 && r.steps_per_collision < min_steps_per_collision) {
    r.verdict = "unstable";
    r.reason = fmt::format("{}: {:.3g} steps per collision {} (need >= {:g})", worst.pair,
                           r.steps_per_collision, at, min_steps_per_collision);
    r.dt_limited = true;
  } else if (r.fraction > max_time_step_fraction) {
    r.verdict = "unstable";
    r.reason = fmt::format("{}: C = {:.3g} > {:g}: far beyond the energy-conservation limit",
                           worst.pair, r.fraction, max_time_step_fraction);
    r.dt_limited = true;
  } else if (wall && wall->overlap_ratio >= 1.0) {
    r.verdict = "unstable";
    r.reason = fmt::format("particle-wall: the elastic {} overlap {} is {:.3g} % of the "
                           "diameter: the particle passes through the wall; {}",
                           law, at, overlap_percent_of_diameter(wall->overlap_ratio),
                           stiffer_advice(in, wall->overlap_ratio));
  } else if (r.overlap_ratio > in.overlap_limit) {
    r.verdict = "warning";
    r.reason = fmt::format("expect overlaps up to {:.2g} % of the diameter {}, above "
                           "dem.overlap_warning ({:g} % of the diameter): {}, or accept them via "
                           "dem.overlap_warning",
                           overlap_percent_of_diameter(r.overlap_ratio), at,
                           overlap_percent_of_diameter(in.overlap_limit),
                           stiffer_advice(in, r.overlap_ratio));
  } else {
    r.verdict = "ok";
    r.reason = v > 0 ? fmt::format("C = {:.3g}, {:.3g} steps per collision", r.fraction,
                                   r.steps_per_collision)
                     : fmt::format("C = {:.3g}", r.fraction);
  }
}

// Above the strict bound but resolved: say once what it costs. Measured by the energy test
// (`elbow study timestep`, README): < 0.05 % from 26 steps per collision up (C <= 0.9 on
// G = 1e7, C <= 1.4 on 1e9); 0.13 % at 17 steps (C = 1.4, 1e7); at most 0.34 % above 10.
std::string strict_bound_note(double v, const ContactTimescales& worst, const TimestepReport& r) {
  const bool strict = v > 0 ? r.steps_per_collision >= strict_steps_per_collision
                            : r.fraction <= accepted_time_step_fraction * (1 + 1e-9);
  if (r.verdict == "unstable" || strict) return "";
  if (v > 0)
    return fmt::format(
        "{}: {:.3g} steps per collision (C = {:.3g}) is below Elbow's strict {:g} (the paper's "
        "own bend step, 5e-6 s, gives 19 for pairs at 7 m/s). In the 500-collision elastic "
        "energy test this costs up to 0.34 % of the rebound speed (0.13 % at 17 steps), against "
        "< 0.05 % from {:g} steps up; for strict energy conservation use dem.dt <= {:.3g} s",
        worst.pair, worst.steps_per_collision, worst.fraction, strict_steps_per_collision,
        strict_steps_per_collision, r.recommended_dt);
  return fmt::format(
      "{}: C = {:.3g} is above Elbow's strict C = {:g} (the paper's own bend step, 5e-6 s, "
      "gives 1.40 for pairs). In the 500-collision elastic energy test C up to 2 costs up to "
      "0.34 % of the rebound speed, against < 0.05 % at C <= 0.9; for strict energy "
      "conservation use dem.dt <= {:.3g} s",
      worst.pair, worst.fraction, accepted_time_step_fraction, r.recommended_dt);
}

} // namespace

TimestepReport check_timestep(const TimestepCheckInput& in) {
  TimestepReport r;
  r.model = in.model;
  r.dt = in.dt;
  r.impact_speed = in.impact_speed;
  r.impact_source = in.impact_source;
  r.overlap_limit = in.overlap_limit;
  r.radius = in.radius;
  const Material& particle = in.particle;
  const double radius = in.radius, v = in.impact_speed;
  const double mass = particle.density * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
  r.rayleigh = std::numbers::pi * radius * std::sqrt(particle.density / particle.shear_modulus) /
               (0.1631 * particle.poisson + 0.8766);
  if (in.walls || !in.pairs)
    r.contacts.push_back(contact_timescales(in, "particle-wall", in.wall, radius, mass));
  if (in.pairs)
    r.contacts.push_back(
        contact_timescales(in, "particle-particle", particle, 0.5 * radius, 0.5 * mass));

  double sqrt_mk = 1e300, t_c = 1e300;
  const ContactTimescales* worst =
      &r.contacts.front(); // fewest steps per collision, else largest C
  for (const auto& c : r.contacts) {
    sqrt_mk = std::min(sqrt_mk, c.sqrt_m_over_k);
    r.fraction = std::max(r.fraction, c.fraction);
    r.overlap_ratio = std::max(r.overlap_ratio, c.overlap_ratio);
    if (c.collision_time > 0) t_c = std::min(t_c, c.collision_time);
    if (v > 0 ? c.steps_per_collision < worst->steps_per_collision : c.fraction > worst->fraction)
      worst = &c;
  }
  r.steps_per_collision = t_c < 1e300 ? t_c / in.dt : 0;
  // The strict bound: enough steps per collision when the impact speed is known (and C <= 2),
  // else the paper's rule with Elbow's C = 0.9.
  r.recommended_dt =
      t_c < 1e300 ? std::min(t_c / strict_steps_per_collision, max_time_step_fraction * sqrt_mk)
                  : accepted_time_step_fraction * sqrt_mk;
  set_verdict(in, *worst, r);
  r.note = strict_bound_note(v, *worst, r);
  return r;
}

GasCflReport check_gas_cfl(double inlet_velocity, double dt, double cell_size, double substep_cfl) {
  GasCflReport r;
  r.inlet_velocity = inlet_velocity;
  r.dt = dt;
  r.cell_size = cell_size;
  r.substep_cfl = substep_cfl;
  r.accuracy_cfl = gas_accuracy_cfl;
  const double u_max = gas_cfl_overspeed * inlet_velocity;
  r.cfl = u_max * dt / cell_size;
  r.sweeps = std::max(1, int(std::ceil(r.cfl / substep_cfl - 1e-12)));
  r.recommended_dt = u_max > 0 ? gas_accuracy_cfl * cell_size / u_max : 0;
  const std::string cost = fmt::format(
      "convection is sub-stepped to CFL <= {:g}: {} sweeps per direction per gas step instead of 1",
      substep_cfl, r.sweeps);
  if (r.cfl <= gas_accuracy_cfl) {
    r.verdict = "ok";
    r.reason = fmt::format("CFL {:.3g}", r.cfl);
    if (r.sweeps > 1) r.note = cost;
  } else {
    // Bounded at any CFL, but the advecting velocity is frozen over the step (docs/gas.md);
    // measured: H-V bend, 16 m/s, 5 mm, 0.4 s: pressure drop 245 Pa at CFL 2.4, 293 Pa at
    // 6.1 and 336 Pa at 12.2.
    r.verdict = "warning";
    r.reason = fmt::format(
        "CFL {:.3g} > {:g}: the {} and stays bounded, but its advecting velocity is frozen over "
        "the step, so the flow depends on gas.dt (H-V bend at 16 m/s: pressure drop +20 % at CFL "
        "6, "
        "+37 % at CFL 12, over the paper's CFL 2.4)",
        r.cfl, gas_accuracy_cfl, cost);
  }
  return r;
}

std::string GasCflReport::text() const {
  std::string out;
  out += fmt::format("gas: largest face speed ~ {:g} x gas.inlet_velocity = {:.3g} m/s (the bend's "
                     "inner-wall overspeed)\n",
                     gas_cfl_overspeed, gas_cfl_overspeed * inlet_velocity);
  out += fmt::format("gas.dt                             {:.6g} s  (CFL {:.3g} on {:g} m cells, "
                     "{} convective sweep(s) per direction)\n",
                     dt, cfl, cell_size, sweeps);
  out += fmt::format("gas verdict: {} ({})\n", verdict, reason);
  if (!note.empty()) out += fmt::format("note: {}\n", note);
  if (verdict != "ok")
    out += fmt::format("use gas.dt <= {:.3g} s (--set gas.dt={:.3g})\n", recommended_dt,
                       recommended_dt);
  return out;
}

std::string TimestepReport::text() const {
  std::string out = fmt::format("smallest particle radius           {:.6g} m\n", radius);
  for (const auto& c : contacts) {
    out += fmt::format("{}:\n", c.pair);
    if (model == ContactModel::linear_spring_dashpot)
      out += fmt::format("  k_n (linear, at the impact speed) {:.6g} N/m\n", c.stiffness);
    else
      out += fmt::format("  k_n = (4/3) E* sqrt(R*)          {:.6g} N/m^1.5\n", c.stiffness);
    out += fmt::format("  m*                               {:.6g} kg\n", c.effective_mass);
    out += fmt::format("  sqrt(m*/k_n)                     {:.6g} s  (C = {:.4g})\n",
                       c.sqrt_m_over_k, c.fraction);
    if (c.collision_time > 0) {
      const bool linear = model == ContactModel::linear_spring_dashpot;
      out += fmt::format("  {:<32} {:.6g} s  ({:.4g} steps)\n",
                         linear ? "collision time (damped, exact)" : "Hertz collision time",
                         c.collision_time, c.steps_per_collision);
      out += fmt::format("  {:<32} {:.4g} % of the diameter\n",
                         linear ? "max overlap (damped, exact)" : "elastic Hertz max overlap",
                         overlap_percent_of_diameter(c.overlap_ratio));
    }
  }
  out += fmt::format("Rayleigh time step                 {:.6g} s\n", rayleigh);
  out += fmt::format("dem.dt                             {:.6g} s  (C = {:.4g})\n", dt, fraction);
  if (impact_speed > 0)
    out += fmt::format("impact speed                       {:g} m/s  ({})\n", impact_speed,
                       impact_source);
  else
    out += "impact speed                       unknown: set check.impact_speed\n";
  out += fmt::format("verdict: {} ({})\n", verdict, reason);
  if (!note.empty()) out += fmt::format("note: {}\n", note);
  if (dt_limited)
    out += fmt::format("use dem.dt <= {:.3g} s (--set dem.dt={:.3g})\n", recommended_dt,
                       recommended_dt);
  return out;
}

} // namespace elbow
