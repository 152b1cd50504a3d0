// SPDX-License-Identifier: MIT
// Mixing-length turbulence (docs/gas.md, "Turbulence"): nu_t = l_m^2 |S| in the interior
// with Nikuradse's pipe mixing length, and nu_t = kappa u_tau y D^2 in the wall cells,
// u_tau from the law of the wall and D the van Driest damping.
#include "systems/gas/gas_parallel.hpp"
#include "systems/gas/gas_systems.hpp"
#include "systems/gas/wall_function.hpp"
#include <algorithm>
#include <cmath>

namespace elbow {
namespace {

constexpr double kAplus = 26.0;             // van Driest damping constant
constexpr double kNuTCapFactor = 0.1;       // limiter: nu_t <= 0.1 U_ref R (far above the pipe's
                                            // peak 0.07 u_tau R; binds only in a transient)
constexpr double kWallDistanceFloor = 0.05; // limiter: wall-cell y >= 0.05 h

// |S| = (2 S_ij S_ij)^1/2 at the cell centre: exact face differences on the diagonal,
// central differences of the cell-centre velocity off it (one-sided at the edge).
double strain_rate(const FluidGrid& grid, const Vec3Array& u, const Vec3Array& uc, std::size_t c) {
  const double h = grid.h;
  double G[3][3];
  for (int i = 0; i < 3; ++i) {
    const double* ui = u.component(i);
    const double* uci = uc.component(i);
    for (int j = 0; j < 3; ++j) {
      if (i == j) {
        const std::int32_t p = grid.nb[dir_plus(i)][c];
        G[i][i] = ((p >= 0 ? ui[p] : 0.0) - ui[c]) / h;
        continue;
      }
      const std::int32_t m = grid.nb[dir_minus(j)][c], p = grid.nb[dir_plus(j)][c];
      if (m >= 0 && p >= 0)
        G[i][j] = (uci[p] - uci[m]) / (2 * h);
      else if (p >= 0)
        G[i][j] = (uci[p] - uci[c]) / h;
      else if (m >= 0)
        G[i][j] = (uci[c] - uci[m]) / h;
      else
        G[i][j] = 0;
    }
  }
  double ss = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double sij = 0.5 * (G[i][j] + G[j][i]);
      ss += sij * sij;
    }
  return std::sqrt(2.0 * ss);
}

// Nikuradse's mixing length of a pipe of radius R at wall distance y (capped at R).
double nikuradse_mixing_length(double y, double R) {
  const double eta = std::clamp(1.0 - y / R, 0.0, 1.0);
  const double e2 = eta * eta;
  return R * (0.14 - 0.08 * e2 - 0.06 * e2 * e2);
}

} // namespace

void gas_turbulence(const FluidGrid& grid, const GasSolverSettings& s, const GasVelocity& velocity,
                    const GasCellVelocity& centre, GasTurbulence& turbulence,
                    GasTurbulenceReport& report) {
  const std::size_t n = grid.n_cells, nf = grid.n_fluid;
  std::vector<double>& nu_t = turbulence.nu_t;
  std::vector<double>& u_tau = turbulence.u_tau;
  report = GasTurbulenceReport{};
  if (s.turbulence == TurbulenceModel::laminar) {
    std::fill(nu_t.begin(), nu_t.end(), 0.0);
    return;
  }
  const double h = grid.h, R = grid.pipe_radius, nu = s.viscosity / s.density;
  const double nu_t_max = kNuTCapFactor * s.reference_velocity() * R;
  const Vec3Array& uc = centre.uc;
  report.limiters = gas::deterministic_reduce<GasLimiterCounts>(
      nf, GasLimiterCounts{},
      [&](std::size_t b, std::size_t e) {
        GasLimiterCounts lim;
        for (std::size_t c = b; c < e; ++c) {
          const double y = grid.wall_distance[c];
          double nt;
          if (grid.near_wall[c]) {
            // friction velocity and van Driest damping only in the wall cells: one cell
            // further out y+ > 100 on the bend grids and the damping is 1 to 1e-3
            const double speed =
                std::sqrt(uc.x[c] * uc.x[c] + uc.y[c] * uc.y[c] + uc.z[c] * uc.z[c]);
            const double y_law = std::max(y, kWallDistanceFloor * h);
            if (y_law > y) ++lim.wall_distance_floor;
            const wall_law::FrictionVelocity fv =
                wall_law::friction_velocity(speed, y_law, nu, u_tau[c]);
            if (fv.log_floor_bound) ++lim.log_law_floor;
            const double damp = 1.0 - std::exp(-y * fv.u_tau / (nu * kAplus));
            u_tau[c] = fv.u_tau;
            nt = wall_law::kappa * fv.u_tau * y_law * damp * damp;
          } else {
            u_tau[c] = 0;
            const double lm = nikuradse_mixing_length(y, R);
            nt = lm * lm * strain_rate(grid, velocity.u, uc, c);
          }
          if (nt > nu_t_max) {
            nt = nu_t_max;
            ++lim.nu_t_cap;
          }
          nu_t[c] = nt;
        }
        return lim;
      },
      [](GasLimiterCounts a, const GasLimiterCounts& b) { return a += b; });
  for (std::size_t c = nf; c < n; ++c) {
    const std::int32_t src = grid.ghost_source[c - nf];
    nu_t[c] = src >= 0 ? nu_t[src] : 0.0;
    u_tau[c] = src >= 0 ? u_tau[src] : 0.0;
  }
}

} // namespace elbow
