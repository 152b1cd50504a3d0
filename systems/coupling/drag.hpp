// SPDX-License-Identifier: MIT
// Gas-particle force laws (docs/coupling.md, "Forces on a particle"): pure functions of scalars and
// vectors. Each drag law is written as f_drag = beta (u - v), with beta >= 0 the drag
// coefficient in kg/s (what a point-implicit gas step puts on its diagonal), evaluated
// through C_D Re so that it stays finite at zero slip.
#pragma once
#include "components/coupling.hpp"
#include "components/gas_settings.hpp"
#include "components/vec3.hpp"
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace elbow {

// Particle Reynolds number Re = eps_g rho_g d |u - v| / mu_g (eps_g = 1 in the simplified model).
inline double particle_reynolds(const GasProperties& gas, double diameter, double eps_g,
                                double slip_speed) {
  return eps_g * gas.density * diameter * slip_speed / gas.viscosity;
}

// C_D Re of Schiller-Naumann as docs/coupling.md states it: 24 (Re <= 0.5), 24 (1 + 0.15 Re^0.687)
// (0.5 < Re <= 1000), 0.44 Re (Re > 1000).
// The three ranges as selects, with Re^0.687 given: it is only read where 0.5 < Re <= 1000
// (schiller_naumann_uses_power), so a block of particles can take the pow of only those.
inline bool schiller_naumann_uses_power(double re) {
  return re > 0.5 && re <= 1000.0;
}
inline double schiller_naumann_cd_re_of_power(double re, double power) {
  return re <= 0.5 ? 24.0 : re <= 1000.0 ? 24.0 * (1.0 + 0.15 * power) : 0.44 * re;
}
inline double schiller_naumann_cd_re(double re) {
  return schiller_naumann_cd_re_of_power(re, schiller_naumann_uses_power(re) ? std::pow(re, 0.687)
                                                                             : 0.0);
}

// Di Felice: C_D Re = (0.63 sqrt(Re) + 4.8)^2 (Dallavalle) and the exponent
// chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2) of the voidage function eps^(2 - chi)
// (Di Felice 1994, as in Zhou et al. 2010).
inline double di_felice_cd_re(double re) {
  const double a = 0.63 * std::sqrt(re) + 4.8;
  return a * a;
}
inline double di_felice_chi(double re) {
  if (!(re > 0.0)) return 3.7;
  const double l = 1.5 - std::log10(re);
  return 3.7 - 0.65 * std::exp(-0.5 * l * l);
}

// Drag coefficient beta (kg/s) of a sphere of diameter d with slip speed |u - v| in gas of
// volume fraction eps_g: f_drag = beta (u - v). From f = 1/2 C_D rho_g A |u - v| (u - v),
// A = pi d^2 / 4, and C_D = (C_D Re) / Re with Re = eps_g rho_g d |u - v| / mu_g:
// beta = (C_D Re) A mu_g / (2 eps_g d) (times eps^(2 - chi) for Di Felice).
// A mu_g / (2 eps_g d), A = pi d^2 / 4: beta = (C_D Re) times this.
inline double drag_per_cd_re(const GasProperties& gas, double diameter, double eps_g) {
  const double area = 0.25 * std::numbers::pi * diameter * diameter;
  return area * gas.viscosity / (2.0 * eps_g * diameter);
}
inline double drag_coefficient(DragLaw law, const GasProperties& gas, double diameter, double eps_g,
                               double slip_speed) {
  const double re = particle_reynolds(gas, diameter, eps_g, slip_speed);
  const double stokes_like = drag_per_cd_re(gas, diameter, eps_g);
  if (law == DragLaw::di_felice)
    return di_felice_cd_re(re) * stokes_like * std::pow(eps_g, 2.0 - di_felice_chi(re));
  return schiller_naumann_cd_re(re) * stokes_like;
}

// The Schiller-Naumann drag coefficients of `count` particles at once, with drag_coefficient's
// own pieces, so that all but the pow of 0.5 < Re <= 1000 (a scalar call per particle)
// vectorises. Bitwise drag_coefficient's result.
inline void schiller_naumann_coefficients(const GasProperties& gas, std::size_t count,
                                          const double* diameter, const double* eps_g,
                                          const double* slip_speed, double* beta) {
  constexpr std::size_t block = 256;
  double re[block], stokes_like[block], power[block];
  for (std::size_t b = 0; b < count; b += block) {
    const std::size_t m = std::min(block, count - b);
    for (std::size_t k = 0; k < m; ++k) {
      const double d = diameter[b + k], eps = eps_g[b + k];
      re[k] = particle_reynolds(gas, d, eps, slip_speed[b + k]);
      stokes_like[k] = drag_per_cd_re(gas, d, eps);
    }
    for (std::size_t k = 0; k < m; ++k)
      power[k] = schiller_naumann_uses_power(re[k]) ? std::pow(re[k], 0.687) : 0.0;
    for (std::size_t k = 0; k < m; ++k)
      beta[b + k] = schiller_naumann_cd_re_of_power(re[k], power[k]) * stokes_like[k];
  }
}

// Terminal velocity of a sphere of diameter d and density rho_p falling in still gas under
// gravity g: the speed where the drag beta(v) v balances the weight less the buoyancy, by
// bisection (beta(v) v grows with v for both laws). For 2.8 mm pellets of 1123 kg/m^3 in air,
// Schiller-Naumann gives 8.7 m/s (Newton's C_D = 0.44 regime).
inline double terminal_velocity(DragLaw law, const GasProperties& gas, double diameter,
                                double particle_density, double g) {
  const double volume = std::numbers::pi * diameter * diameter * diameter / 6.0;
  const double weight = volume * (particle_density - gas.density) * g;
  if (!(weight > 0)) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (drag_coefficient(law, gas, diameter, 1.0, hi) * hi < weight && hi < 1e6)
    hi *= 2.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (drag_coefficient(law, gas, diameter, 1.0, mid) * mid < weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Drag force on the particle, f_drag = beta (u - v).
inline Vec3 drag_force(DragLaw law, const GasProperties& gas, double diameter, double eps_g,
                       const Vec3& slip) {
  return drag_coefficient(law, gas, diameter, eps_g, slip.norm()) * slip;
}

// Pressure-gradient (buoyancy) force f_B = -V_p grad p (docs/coupling.md).
inline Vec3 pressure_gradient_force(double radius, const Vec3& grad_p) {
  const double volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  return -volume * grad_p;
}

// Momentum bookkeeping (docs/coupling.md, Zhou et al. 2010 "model A"): what the particle feels and
// what goes into the gas momentum sink S. Traditional: the gas has -eps_g grad p, so only
// the drag is deposited; simplified: the gas has -grad p with eps_g = 1, drag + f_B is
// deposited. The particle feels drag + f_B in both.
struct GasForceSplit {
  Vec3 on_particle; // N
  Vec3 deposited;   // N, into S (the gas equations carry -S)
};
inline GasForceSplit split_gas_force(GasModel model, const Vec3& drag, const Vec3& f_b) {
  return {drag + f_b, model == GasModel::traditional ? drag : Vec3(drag + f_b)};
}

} // namespace elbow
