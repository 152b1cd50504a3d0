// SPDX-License-Identifier: MIT
#include "engine/core/gas_stage.hpp"
#include "components/pipe_geometry.hpp"
#include "systems/gas/gas_grid.hpp"
#include "systems/gas/gas_systems.hpp"

namespace elbow {

void add_gas_systems(Stage& stage, const GasSolverSettings& settings) {
  const bool traditional = settings.model == GasModel::traditional;
  if (traditional)
    stage.add(system_node<&gas_volume_fraction_ghosts>("gas_volume_fraction_ghosts"));
  if (settings.turbulence == TurbulenceModel::k_epsilon) {
    stage.add(system_node<&gas_strain_rate>("gas_strain_rate"));
    stage.add(system_node<&gas_k_transport>("gas_k_transport"));
    stage.add(system_node<&gas_epsilon_transport>("gas_epsilon_transport"));
  }
  stage.add(system_node<&gas_turbulence>("gas_turbulence"));
  stage.add(system_node<&gas_face_forcing>("gas_face_forcing"));
  stage.add(system_node<&gas_advecting_velocity>("gas_advecting_velocity"));
  stage.add(system_node<&gas_face_viscosity>("gas_face_viscosity"));
  stage.add(system_node<&gas_convection>("gas_convection"));
  stage.add(system_node<&gas_diffusion_sources>("gas_diffusion_sources"));
  stage.add(system_node<&gas_pressure_solve>("gas_pressure_solve"));
  stage.add(system_node<&gas_velocity_correction>("gas_velocity_correction"));
  stage.add(system_node<&gas_boundary_conditions>("gas_boundary_conditions"));
  stage.add(system_node<&gas_cell_velocity>("gas_cell_velocity"));
  stage.add(system_node<&gas_flux_diagnostics>("gas_flux_diagnostics"));
  if (traditional)
    stage.add(system_node<&gas_volume_fraction_advance>("gas_volume_fraction_advance"));
  stage.add(system_node<&gas_monitor_update>("gas_monitor_update"));
}

void init_gas_world(World& w, const PipeSystem& pipe, const GasSolverSettings& settings,
                    const FluidGridOptions& options) {
  w.get<GasSolverSettings>() = settings;
  FluidGrid& grid = w.get<FluidGrid>();
  FluidGridOptions o = options;
  o.cell_size = settings.cell_size; // one source of truth: the settings
  grid = build_fluid_grid(pipe, o);
  init_gas_fields(grid, w.get<GasVelocity>(), w.get<GasCellVelocity>(), w.get<GasPressure>(),
                  w.get<GasTurbulence>(), w.get<GasVolumeFraction>(), w.get<GasMomentumSource>(),
                  w.get<GasFaceViscosity>(), w.get<GasFaceForcing>(), w.get<GasAdvectingVelocity>(),
                  w.get<GasPredictedVelocity>());
  init_k_epsilon(grid, settings, w.get<GasTurbulentEnergy>(), w.get<GasDissipationRate>(),
                 w.get<GasStrainRate>());
  init_pressure_solver(grid, w.get<PressureSolverState>());
  w.get<GasMonitor>() = GasMonitor{};
  // the stage applies the boundary conditions at the end of each step; the first step
  // starts from them too
  gas_boundary_conditions(grid, settings, w.get<GasVelocity>());
  gas_cell_velocity(grid, w.get<GasVelocity>(), w.get<GasCellVelocity>());
}

void set_gas_pressure_stations(World& w, const PipeSystem& pipe) {
  GasMonitor& m = w.get<GasMonitor>();
  const double d = 2.0 * pipe.radius;
  m.has_stations = true;
  m.upstream_point = centreline_at(pipe, d).point;
  m.downstream_point = centreline_at(pipe, pipe.total_length - d).point;
  m.station_distance = pipe.total_length - 2.0 * d;
}

GasRig::GasRig(const PipeSystem& pipe, const GasSolverSettings& settings,
               const FluidGridOptions& options)
    : world_(std::make_unique<World>()) {
  init_gas_world(*world_, pipe, settings, options);
  if (!options.periodic) set_gas_pressure_stations(*world_, pipe);
  add_gas_systems(stage_, settings);
  stage_.build(*world_, profiler_);
}

const GasStepReport& GasRig::step(bool graph) {
  GasClock& clock = world_->get<GasClock>();
  clock.step += 1;
  clock.time = double(clock.step) * world_->get<GasSolverSettings>().dt;
  graph ? stage_.run() : stage_.run_sequential();
  return world_->get<GasMonitor>().last;
}

} // namespace elbow
