// SPDX-License-Identifier: MIT
// The gas step as scheduler systems: each wraps one solver function (gas_solver.hpp) and
// names the components it reads (const) and writes, so the task graph is derived from
// these signatures like every other stage's.
#pragma once
#include "components/fluid_cells.hpp"
#include "components/gas_monitor.hpp"
#include "components/settings.hpp"
#include "systems/gas/gas_solver.hpp"
#include <vector>

namespace elbow {

void gas_boundary(const FluidGrid& grid, const GasSolverSettings& settings, FluidCells& cells);
void gas_turbulence_system(const FluidGrid& grid, const GasSolverSettings& settings,
                           FluidCells& cells);
void gas_predictor(const FluidGrid& grid, const GasSolverSettings& settings,
                   const FluidCells& cells, GasWorkspace& work, GasMonitor& monitor);
void gas_pressure(const FluidGrid& grid, const GasSolverSettings& settings,
                  const GasWorkspace& work, PressureSolverState& pressure, FluidCells& cells,
                  GasMonitor& monitor);
void gas_correction(const FluidGrid& grid, const GasSolverSettings& settings,
                    const GasWorkspace& work, FluidCells& cells);
// Boundary values after the correction, the flux balance and the monitor history.
void gas_finish_step(const FluidGrid& grid, const GasSolverSettings& settings,
                     const SimClock& clock, FluidCells& cells, GasMonitor& monitor);

} // namespace elbow
