// SPDX-License-Identifier: MIT
// The eddy viscosity (docs/gas.md, "Turbulence"): in the interior nu_t = l_m^2 |S| with
// Nikuradse's pipe mixing length, or C_mu k^2 / epsilon of the k-epsilon model; in the wall
// cells, under both, nu_t = kappa u_tau y D^2, u_tau from the law of the wall and D the van
// Driest damping.
#include "systems/gas/gas_parallel.hpp"
#include "systems/gas/gas_systems.hpp"
#include "systems/gas/k_epsilon.hpp"
#include "systems/gas/mixing_length.hpp"
#include "systems/gas/strain_rate.hpp"
#include "systems/gas/wall_function.hpp"
#include <algorithm>
#include <array>
#include <cmath>

namespace elbow {
namespace {

constexpr double kAplus = 26.0;             // van Driest damping constant
constexpr double kNuTCapFactor = 0.1;       // limiter: nu_t <= 0.1 U_ref R (far above the pipe's
                                            // peak 0.07 u_tau R; binds only in a transient)
constexpr double kWallDistanceFloor = 0.05; // limiter: wall-cell y >= 0.05 h

} // namespace

void gas_turbulence(const FluidGrid& grid, const GasSolverSettings& s, const GasVelocity& velocity,
                    const GasCellVelocity& centre, const GasTurbulentEnergy& energy,
                    const GasDissipationRate& dissipation, GasTurbulence& turbulence,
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
  const bool k_eps = s.turbulence == TurbulenceModel::k_epsilon;
  const double* k = k_eps ? energy.k.data() : nullptr;
  const double* eps = k_eps ? dissipation.epsilon.data() : nullptr;
  constexpr std::size_t chunk = 512; // cells per batch of wall friction velocities
  report.limiters = gas::deterministic_reduce<GasLimiterCounts>(
      nf, GasLimiterCounts{},
      [&](std::size_t b, std::size_t e) {
        GasLimiterCounts lim;
        for (std::size_t b0 = b; b0 < e; b0 += chunk) {
          const std::size_t e0 = std::min(e, b0 + chunk);
          // The wall cells' friction velocities first, batched (wall_law::friction_velocities:
          // friction_velocity's values, cell by cell); the loop below takes them in order.
          std::array<double, chunk> speed, y_law, guess, wall_u_tau;
          std::array<std::uint8_t, chunk> floor_bound, log_law;
          std::size_t n_wall = 0;
          for (std::size_t c = b0; c < e0; ++c) {
            if (!grid.near_wall[c]) continue;
            const double y = grid.wall_distance[c];
            speed[n_wall] = std::sqrt(uc.x[c] * uc.x[c] + uc.y[c] * uc.y[c] + uc.z[c] * uc.z[c]);
            y_law[n_wall] = std::max(y, kWallDistanceFloor * h);
            if (y_law[n_wall] > y) ++lim.wall_distance_floor;
            guess[n_wall] = u_tau[c];
            ++n_wall;
          }
          wall_law::friction_velocities(n_wall, speed.data(), y_law.data(), nu, guess.data(),
                                        wall_u_tau.data(), floor_bound.data(), log_law.data());
          std::size_t next_wall = 0;
          for (std::size_t c = b0; c < e0; ++c) {
            const double y = grid.wall_distance[c];
            double nt;
            if (grid.near_wall[c]) {
              // friction velocity and van Driest damping only in the wall cells: one cell
              // further out y+ > 100 on the bend grids and the damping is 1 to 1e-3
              const std::size_t k = next_wall++;
              lim.log_law_floor += floor_bound[k];
              const double ut = wall_u_tau[k];
              const double damp = 1.0 - std::exp(-y * ut / (nu * kAplus));
              u_tau[c] = ut;
              nt = wall_law::kappa * ut * y_law[k] * damp * damp;
            } else if (k_eps) {
              u_tau[c] = 0;
              nt = k_epsilon::eddy_viscosity(k[c], eps[c]);
            } else {
              u_tau[c] = 0;
              const double lm = gas::nikuradse_mixing_length(y, R);
              nt = lm * lm * std::sqrt(gas::strain_rate_squared(grid, velocity.u, uc, c));
            }
            if (nt > nu_t_max) {
              nt = nu_t_max;
              ++lim.nu_t_cap;
            }
            nu_t[c] = nt;
          }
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
