// SPDX-License-Identifier: MIT
// End of the gas step: the velocity correction, the flux diagnostics, the volume-fraction
// bookkeeping and the monitor.
#include "systems/gas/gas_kernels.hpp"
#include "systems/gas/gas_parallel.hpp"
#include "systems/gas/gas_sampling.hpp"
#include "systems/gas/gas_systems.hpp"
#include <algorithm>
#include <cmath>

namespace elbow {

void gas_velocity_correction(const FluidGrid& grid, const GasSolverSettings& s,
                             const GasPressure& pressure, const GasPredictedVelocity& predicted,
                             GasVelocity& velocity) {
  const double k = s.dt / (s.density * grid.h);
  const std::vector<double>& p = pressure.increment;
  gas::parallel_blocks(grid.n_cells, [&](std::size_t b, std::size_t e) {
    for (int a = 0; a < 3; ++a) {
      const double* us = predicted.u_star.component(a);
      double* uo = velocity.u.component(a);
      for (std::size_t c = b; c < e; ++c) {
        const auto fk = FaceKind(grid.face[a][c]);
        if (fk == FaceKind::interior || fk == FaceKind::outlet) {
          const std::int32_t m = grid.nb[dir_minus(a)][c];
          uo[c] = us[c] - k * (p[c] - p[m]);
        } else if (fk == FaceKind::closed) {
          uo[c] = 0.0;
        } else {
          uo[c] = us[c];
        }
      }
    }
  });
}

void gas_flux_diagnostics(const FluidGrid& grid, const GasSolverSettings& s,
                          const GasVelocity& velocity, const GasVolumeFraction& vf,
                          GasFluxReport& rep) {
  rep = GasFluxReport{};
  const double h2 = grid.h * grid.h;
  const bool trad = s.model == GasModel::traditional;
  const Vec3Array& u = velocity.u;
  auto plane_flow = [&](const std::vector<std::int32_t>& cells,
                        const std::vector<std::uint8_t>& axes, int sign) {
    double q = 0;
    for (std::size_t f = 0; f < cells.size(); ++f) {
      const std::int32_t c = cells[f];
      const int a = axes[f];
      q += sign * grid.open[a][c] * gas::face_eps(trad, vf.eps_g, c, grid.nb[dir_minus(a)][c]) *
           u.component(a)[c] * h2;
    }
    return q;
  };
  rep.inlet = plane_flow(grid.inlet_cell, grid.inlet_axis_of, grid.inlet_sign);
  rep.outlet = plane_flow(grid.outlet_cell, grid.outlet_axis_of, grid.outlet_sign);
  const double vol = grid.h * h2;
  if (trad) // the gas the particles displace or free: in the traditional model in - out = this
    for (std::size_t i = 0; i < grid.n_fluid; ++i)
      rep.storage += grid.volume_fraction[i] * vol * (vf.eps_g[i] - vf.eps_g_prev[i]) / s.dt;
  const double norm = 1.0 / (s.reference_velocity() * h2);
  rep.max_divergence = gas::deterministic_max(grid.n_fluid, [&](std::size_t b, std::size_t e) {
    double v = 0;
    for (std::size_t i = b; i < e; ++i) {
      double div = gas::cell_net_outflow(grid, u, trad, vf.eps_g, i) * h2;
      if (trad) div += grid.volume_fraction[i] * vol * (vf.eps_g[i] - vf.eps_g_prev[i]) / s.dt;
      v = std::max(v, std::abs(div) * norm);
    }
    return v;
  });
}

void gas_volume_fraction_advance(GasVolumeFraction& vf) {
  vf.eps_g_prev = vf.eps_g;
}

void gas_monitor_update(const FluidGrid& grid, const GasClock& clock,
                        const GasSolverSettings& settings, const GasPressure& pressure,
                        const GasTurbulenceReport& turbulence, const GasTransportReport& transport,
                        const GasConvectionReport& convection, const GasDiffusionReport& diffusion,
                        const GasPressureReport& solve, const GasFluxReport& f,
                        const GasFaceForcing& forcing, GasMonitor& monitor) {
  if (forcing.interval_end >= 0) {
    monitor.exchange_interval_end.push_back(forcing.interval_end);
    monitor.exchange_received.push_back(forcing.received);
  }
  GasStepReport& r = monitor.last;
  r.poisson_iterations = solve.iterations;
  r.poisson_residual = solve.residual;
  r.max_cfl = convection.max_cfl;
  r.max_cfl_sum = convection.max_cfl_sum;
  r.convective_substeps = convection.convective_substeps;
  r.convective_passes = convection.convective_passes;
  r.diffusive_substeps = diffusion.diffusive_substeps;
  r.inlet_flux = f.inlet;
  r.outlet_flux = f.outlet;
  r.max_divergence = f.max_divergence;
  r.limiters = turbulence.limiters;
  r.limiters += diffusion.limiters;
  r.limiters += transport.limiters; // k-epsilon only: zero under the other closures
  ++monitor.steps;
  monitor.limiters += r.limiters;
  monitor.poisson_iterations += std::uint64_t(r.poisson_iterations);
  monitor.max_poisson_iterations = std::max(monitor.max_poisson_iterations, r.poisson_iterations);
  monitor.max_poisson_residual = std::max(monitor.max_poisson_residual, r.poisson_residual);
  monitor.max_cfl = std::max(monitor.max_cfl, r.max_cfl);
  monitor.max_convective_substeps =
      std::max(monitor.max_convective_substeps, r.convective_substeps);
  if (f.inlet != 0.0)
    monitor.max_mass_imbalance = std::max(
        monitor.max_mass_imbalance, std::abs(f.outlet + f.storage - f.inlet) / std::abs(f.inlet));
  monitor.max_divergence = std::max(monitor.max_divergence, f.max_divergence);
  if (!std::isfinite(f.outlet) || !std::isfinite(f.max_divergence)) ++monitor.non_finite;
  if (!monitor.has_stations) return;
  monitor.time.push_back(double(clock.step) * settings.dt);
  monitor.pressure_drop.push_back(gas_sample_pressure(grid, pressure, monitor.upstream_point) -
                                  gas_sample_pressure(grid, pressure, monitor.downstream_point));
  monitor.inlet_flux.push_back(f.inlet);
  monitor.outlet_flux.push_back(f.outlet);
}

} // namespace elbow
