// SPDX-License-Identifier: MIT
#include "systems/gas/gas_systems.hpp"
#include <algorithm>
#include <cmath>

namespace elbow {

void gas_boundary(const FluidGrid& grid, const GasSolverSettings& settings, FluidCells& cells) {
  gas_boundary_conditions(grid, settings, cells);
}

void gas_turbulence_system(const FluidGrid& grid, const GasSolverSettings& settings,
                           FluidCells& cells) {
  gas_turbulence(grid, settings, cells.u, cells.uc, cells.u_tau, cells.nu_t);
}

void gas_predictor(const FluidGrid& grid, const GasSolverSettings& settings,
                   const FluidCells& cells, GasWorkspace& work, GasMonitor& monitor) {
  const PredictorReport r = gas_momentum_predictor(grid, settings, cells, work);
  monitor.last.max_cfl = r.max_cfl;
  monitor.last.max_cfl_sum = r.max_cfl_sum;
  monitor.last.convective_substeps = r.convective_substeps;
  monitor.last.convective_passes = r.convective_passes;
  monitor.last.diffusive_substeps = r.diffusive_substeps;
}

void gas_pressure(const FluidGrid& grid, const GasSolverSettings& settings,
                  const GasWorkspace& work, PressureSolverState& pressure, FluidCells& cells,
                  GasMonitor& monitor) {
  const PressureReport r = gas_pressure_solve(grid, settings, cells.eps_g, cells.eps_g_prev,
                                              work.u_star, pressure, cells.p);
  monitor.last.poisson_iterations = r.iterations;
  monitor.last.poisson_residual = r.residual;
}

void gas_correction(const FluidGrid& grid, const GasSolverSettings& settings,
                    const GasWorkspace& work, FluidCells& cells) {
  gas_velocity_correction(grid, settings, cells.p, work.u_star, cells.u);
}

void gas_finish_step(const FluidGrid& grid, const GasSolverSettings& settings,
                     const SimClock& clock, FluidCells& cells, GasMonitor& monitor) {
  gas_boundary_conditions(grid, settings, cells);
  const FluxReport f = gas_fluxes(grid, settings, cells);
  if (settings.model == GasModel::traditional) cells.eps_g_prev = cells.eps_g;
  GasStepReport& r = monitor.last;
  r.inlet_flux = f.inlet;
  r.outlet_flux = f.outlet;
  r.max_divergence = f.max_divergence;
  ++monitor.steps;
  monitor.poisson_iterations += std::uint64_t(r.poisson_iterations);
  monitor.max_poisson_iterations = std::max(monitor.max_poisson_iterations, r.poisson_iterations);
  monitor.max_poisson_residual = std::max(monitor.max_poisson_residual, r.poisson_residual);
  monitor.max_cfl = std::max(monitor.max_cfl, r.max_cfl);
  monitor.max_convective_substeps =
      std::max(monitor.max_convective_substeps, r.convective_substeps);
  if (f.inlet != 0.0)
    monitor.max_mass_imbalance =
        std::max(monitor.max_mass_imbalance, std::abs(f.outlet - f.inlet) / std::abs(f.inlet));
  monitor.max_divergence = std::max(monitor.max_divergence, f.max_divergence);
  if (!std::isfinite(f.outlet) || !std::isfinite(f.max_divergence)) ++monitor.non_finite;
  monitor.time.push_back(clock.time);
  monitor.pressure_drop.push_back(gas_sample_pressure(grid, cells, monitor.upstream_point) -
                                  gas_sample_pressure(grid, cells, monitor.downstream_point));
  monitor.inlet_flux.push_back(f.inlet);
  monitor.outlet_flux.push_back(f.outlet);
}

} // namespace elbow
