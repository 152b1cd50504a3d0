// SPDX-License-Identifier: MIT
#include "engine/timestep_check.hpp"
#include "systems/hertz_mindlin.hpp"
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

TimestepReport check_timestep(double dt, double radius, const Material& particle,
                              const Material& wall, bool walls, bool pairs, double impact_speed) {
  TimestepReport r;
  r.dt = dt;
  r.impact_speed = impact_speed;
  const double mass = particle.density * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
  r.rayleigh = std::numbers::pi * radius * std::sqrt(particle.density / particle.shear_modulus) /
               (0.1631 * particle.poisson + 0.8766);
  auto add = [&](const char* name, const Material& other, double r_eff, double m_eff) {
    const PairConstants pc = mix_materials(particle, other);
    ContactTimescales c;
    c.pair = name;
    c.stiffness = hertz_stiffness(pc.effective_youngs, r_eff);
    c.sqrt_m_over_k = std::sqrt(mass / c.stiffness);
    c.collision_time =
        impact_speed > 0 ? hertz_collision_time(m_eff, r_eff, pc.effective_youngs, impact_speed) : 0;
    r.contacts.push_back(c);
  };
  if (walls || !pairs) add("particle-wall", wall, radius, mass);
  if (pairs) add("particle-particle", particle, 0.5 * radius, 0.5 * mass);

  double sqrt_mk = 1e300, t_c = 1e300;
  for (const auto& c : r.contacts) {
    sqrt_mk = std::min(sqrt_mk, c.sqrt_m_over_k);
    if (c.collision_time > 0) t_c = std::min(t_c, c.collision_time);
  }
  r.fraction = dt / sqrt_mk;
  r.steps_per_collision = t_c < 1e300 ? t_c / dt : 0;
  r.recommended_dt = accepted_time_step_fraction * sqrt_mk;
  if (t_c < 1e300) r.recommended_dt = std::min(r.recommended_dt, t_c / warn_steps_per_collision);

  const bool resolved = t_c >= 1e300 || r.steps_per_collision >= min_steps_per_collision;
  if (!resolved) {
    r.verdict = "unstable";
    r.reason = fmt::format("{:.3g} steps per collision at {:g} m/s (need >= {:g})",
                           r.steps_per_collision, impact_speed, min_steps_per_collision);
  } else if (r.fraction > 2.0) {
    r.verdict = "unstable";
    r.reason = fmt::format("C = {:.3g} > 2: far beyond the energy-conservation limit", r.fraction);
  } else if (r.fraction > accepted_time_step_fraction * (1 + 1e-9)) {
    r.verdict = "warning";
    r.reason = fmt::format("C = {:.3g} exceeds the accepted fraction {:g} (energy error > 0.05 %)",
                           r.fraction, accepted_time_step_fraction);
  } else if (t_c < 1e300 && r.steps_per_collision < warn_steps_per_collision) {
    r.verdict = "warning";
    r.reason = fmt::format("only {:.3g} steps per collision", r.steps_per_collision);
  } else {
    r.verdict = "ok";
    r.reason = fmt::format("C = {:.3g}", r.fraction);
  }
  return r;
}

std::string TimestepReport::text() const {
  std::string out;
  for (const auto& c : contacts) {
    out += fmt::format("{}:\n", c.pair);
    out += fmt::format("  k_n = (4/3) E* sqrt(R*)          {:.6g} N/m^1.5\n", c.stiffness);
    out += fmt::format("  sqrt(m/k_n)                      {:.6g} s\n", c.sqrt_m_over_k);
    if (c.collision_time > 0)
      out += fmt::format("  Hertz collision time at {:g} m/s  {:.6g} s\n", impact_speed,
                         c.collision_time);
  }
  out += fmt::format("Rayleigh time step                 {:.6g} s\n", rayleigh);
  out += fmt::format("dem.dt                             {:.6g} s  (C = {:.4g})\n", dt, fraction);
  if (steps_per_collision > 0)
    out += fmt::format("steps per collision                {:.4g}\n", steps_per_collision);
  else
    out += "steps per collision                n/a (no impact speed: set check.impact_speed)\n";
  out += fmt::format("verdict: {} ({})\n", verdict, reason);
  if (verdict != "ok")
    out += fmt::format("use dem.dt <= {:.3g} s (--set dem.dt={:.3g})\n", recommended_dt, recommended_dt);
  return out;
}

} // namespace elbow
