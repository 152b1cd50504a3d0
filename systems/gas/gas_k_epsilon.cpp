// SPDX-License-Identifier: MIT
// k-epsilon transport (docs/gas.md, "k-epsilon"): the strain rate and the two transport
// equations, each a system of the gas stage. Both equations share one scheme: backward Euler
// with first-order upwind convection through the face velocities and central diffusion, the
// production explicit and the destruction point-implicit, so every coefficient of the cell
// equation is positive and its Jacobi iterates stay positive for any dt (bounded, no clipping
// in a running flow). The unknowns are the interior cells (centre more than one cell from
// the wall: whole cells with all six faces open); the wall cells take the log-layer values
// from the wall law's u_tau, the ghosts the inlet values (inlet) or zero gradient (outlet).
#include "systems/gas/gas_parallel.hpp"
#include "systems/gas/gas_systems.hpp"
#include "systems/gas/k_epsilon.hpp"
#include "systems/gas/mixing_length.hpp"
#include "systems/gas/strain_rate.hpp"
#include <algorithm>
#include <cmath>

namespace elbow {
namespace {

// Jacobi sweeps per equation and step. Each sweep is a fixed-point step of the step's implicit
// equation; a steady flow is a fixed point of any number of sweeps, so the count sets how
// fast k and epsilon follow a transient, not where they settle (docs/gas.md).
constexpr int kSweeps = 4;
// The wall cells' epsilon = u_tau^3 / (kappa y) is taken at y >= h / 2: a cut cell whose centre
// lies nearer the wall (or outside the fluid) stands for fluid up to a cell away, and the log
// layer's 1/y at its centre would feed the interior cells a dissipation many times theirs.
// Measured on the developed pipe (tests/test_gas_k_epsilon.cpp): with 0.05 h, epsilon next to
// the wall cells 1.50 x equilibrium, nu_t 0.85 x, friction 0.972 x Blasius; with 0.5 h 1.39,
// 0.97, 0.995.
constexpr double kWallEpsilonDistance = 0.5;

// Inlet k and epsilon of the ghost cell q: the intensity / length-scale values, or for the
// developed profile the local equilibrium of the 1/7 law with Nikuradse's mixing length
// (k = l_m^2 S^2 / sqrt(C_mu), epsilon = C_mu^3/4 k^3/2 / l_m), not below the intensity's k.
struct InletValues {
  double k, epsilon;
};
InletValues inlet_values(const FluidGrid& g, const GasSolverSettings& s, std::size_t q) {
  const double U = s.reference_velocity();
  const double k_in = k_epsilon::inlet_k(U, s.inlet_turbulence_intensity);
  const InletValues uniform{k_in, k_epsilon::inlet_epsilon(k_in, s.inlet_length_scale)};
  if (s.inlet_profile != InletProfile::developed) return uniform;
  const Vec3 x = cell_centre(g, q);
  Vec3 a = Vec3::Zero();
  a[g.inlet_axis] = 1.0;
  const Vec3 d = x - g.inlet_point;
  const double R = g.pipe_radius;
  const double y = std::clamp(R - (d - d.dot(a) * a).norm(), 0.02 * R, R);
  const double lm = gas::nikuradse_mixing_length(y, R);
  // 1/7 law u = 1.2245 U (y/R)^(1/7): dU/dy = u / (7 y)
  const double S = 1.2245 * U * std::pow(y / R, 1.0 / 7.0) / (7.0 * y);
  const double k = std::max(k_in, lm * lm * S * S / std::sqrt(k_epsilon::C_mu));
  return {k, k_epsilon::inlet_epsilon(k, lm)};
}

// One equation: phi over the step. `source(c)` (per unit volume, >= 0), `rate(c)` (the
// point-implicit destruction rate, >= 0, 1/s), `wall(c)` the wall-cell value, sigma the
// turbulent Prandtl number.
template <class Source, class Rate, class Wall, class Inlet>
void transport(const FluidGrid& g, const GasSolverSettings& s, const Vec3Array& u,
               const std::vector<double>& nu_t, double sigma, Source&& source, Rate&& rate,
               Wall&& wall, Inlet&& inlet, std::vector<double>& phi) {
  const std::size_t nf = g.n_fluid, n = g.n_cells;
  const double h = g.h, h2 = h * h, V = h * h * h, dt = s.dt;
  const double nu = s.viscosity / s.density;
  for (std::size_t c = 0; c < nf; ++c)
    if (g.near_wall[c]) phi[c] = wall(c);
  for (std::size_t q = nf; q < n; ++q)
    if (FluidCellKind(g.kind[q]) == FluidCellKind::inlet_ghost || g.ghost_source[q - nf] < 0)
      phi[q] = inlet(q);
  const std::vector<double> old = phi;
  std::vector<double> next = phi;
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    for (std::size_t q = nf; q < n; ++q) // outlet ghosts: zero gradient
      if (FluidCellKind(g.kind[q]) == FluidCellKind::outlet_ghost && g.ghost_source[q - nf] >= 0)
        phi[q] = phi[std::size_t(g.ghost_source[q - nf])];
    gas::parallel_blocks(nf, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c) {
        if (g.near_wall[c]) continue;
        double a_nb = 0, sum = 0;
        for (int ax = 0; ax < 3; ++ax) {
          const double* ua = u.component(ax);
          const std::int32_t m = g.nb[dir_minus(ax)][c], p = g.nb[dir_plus(ax)][c];
          if (m >= 0) { // minus face: inflow when u > 0
            const double coef = g.open[ax][c] * (std::max(ua[c], 0.0) * h2 +
                                                 (nu + 0.5 * (nu_t[c] + nu_t[m]) / sigma) * h);
            a_nb += coef;
            sum += coef * phi[m];
          }
          if (p >= 0) { // plus face: inflow when u < 0
            const double coef = g.open[ax][p] * (std::max(-ua[p], 0.0) * h2 +
                                                 (nu + 0.5 * (nu_t[c] + nu_t[p]) / sigma) * h);
            a_nb += coef;
            sum += coef * phi[p];
          }
        }
        next[c] = (V / dt * old[c] + V * source(c) + sum) / (V / dt + a_nb + V * rate(c));
      }
    });
    gas::parallel_blocks(nf, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c)
        if (!g.near_wall[c]) phi[c] = next[c];
    });
  }
  for (std::size_t q = nf; q < n; ++q)
    if (FluidCellKind(g.kind[q]) == FluidCellKind::outlet_ghost && g.ghost_source[q - nf] >= 0)
      phi[q] = phi[std::size_t(g.ghost_source[q - nf])];
}

// Raises phi to floor where it is below; returns how many interior cells (the unknowns) it
// raised. Wall cells with u_tau = 0 (centre outside the fluid, or at rest) take the floor by
// design and are not counted.
std::uint64_t apply_floor(const FluidGrid& g, std::vector<double>& phi, double floor) {
  std::uint64_t n = 0;
  for (std::size_t c = 0; c < phi.size(); ++c)
    if (!(phi[c] >= floor)) {
      phi[c] = floor;
      if (c < g.n_fluid && !g.near_wall[c]) ++n;
    }
  return n;
}

} // namespace

void init_k_epsilon(const FluidGrid& grid, const GasSolverSettings& s, GasTurbulentEnergy& energy,
                    GasDissipationRate& dissipation, GasStrainRate& strain) {
  if (s.turbulence != TurbulenceModel::k_epsilon) {
    energy.k.clear();
    dissipation.epsilon.clear();
    strain.s2.clear();
    return;
  }
  const std::size_t n = grid.n_cells;
  const double k_in = k_epsilon::inlet_k(s.reference_velocity(), s.inlet_turbulence_intensity);
  energy.k.assign(n, k_in);
  dissipation.epsilon.assign(n, k_epsilon::inlet_epsilon(k_in, s.inlet_length_scale));
  strain.s2.assign(n, 0.0);
}

void gas_strain_rate(const FluidGrid& grid, const GasVelocity& velocity,
                     const GasCellVelocity& centre, GasStrainRate& strain) {
  gas::parallel_blocks(grid.n_fluid, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c)
      strain.s2[c] =
          grid.near_wall[c] ? 0.0 : gas::strain_rate_squared(grid, velocity.u, centre.uc, c);
  });
}

void gas_k_transport(const FluidGrid& grid, const GasSolverSettings& s, const GasVelocity& velocity,
                     const GasTurbulence& turbulence, const GasStrainRate& strain,
                     const GasDissipationRate& dissipation, GasTurbulentEnergy& energy,
                     GasTransportReport& report) {
  report = GasTransportReport{};
  const std::vector<double>& nu_t = turbulence.nu_t;
  const std::vector<double>& eps = dissipation.epsilon;
  const std::vector<double> k_old = energy.k; // the destruction rate epsilon^n / k^n
  transport(
      grid, s, velocity.u, nu_t, k_epsilon::sigma_k,
      [&](std::size_t c) { return nu_t[c] * strain.s2[c]; },
      [&](std::size_t c) { return eps[c] / k_old[c]; },
      [&](std::size_t c) { return k_epsilon::wall_k(turbulence.u_tau[c]); },
      [&](std::size_t q) { return inlet_values(grid, s, q).k; }, energy.k);
  report.limiters.k_floor = apply_floor(grid, energy.k, k_epsilon::k_floor(s.reference_velocity()));
}

void gas_epsilon_transport(const FluidGrid& grid, const GasSolverSettings& s,
                           const GasVelocity& velocity, const GasTurbulence& turbulence,
                           const GasStrainRate& strain, const GasTurbulentEnergy& energy,
                           GasDissipationRate& dissipation, GasTransportReport& report) {
  const std::vector<double>& k = energy.k;
  const std::vector<double> eps_old = dissipation.epsilon;
  const double y_floor = kWallEpsilonDistance * grid.h;
  transport(
      grid, s, velocity.u, turbulence.nu_t, k_epsilon::sigma_epsilon,
      [&](std::size_t c) { return k_epsilon::C1 * k_epsilon::C_mu * k[c] * strain.s2[c]; },
      [&](std::size_t c) { return k_epsilon::C2 * eps_old[c] / k[c]; },
      [&](std::size_t c) {
        return k_epsilon::wall_epsilon(turbulence.u_tau[c],
                                       std::max(grid.wall_distance[c], y_floor));
      },
      [&](std::size_t q) { return inlet_values(grid, s, q).epsilon; }, dissipation.epsilon);
  report.limiters.epsilon_floor =
      apply_floor(grid, dissipation.epsilon,
                  k_epsilon::epsilon_floor(s.reference_velocity(), grid.pipe_radius));
}

} // namespace elbow
