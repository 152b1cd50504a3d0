// SPDX-License-Identifier: MIT
// The gas step as one stage of scheduled systems: the single definition that `elbow run`,
// the tests and bench_gas all run. The stage's graph comes from the systems' signatures
// (systems/gas/gas_systems.hpp).
#pragma once
#include "components/fluid_grid.hpp"
#include "components/gas_settings.hpp"
#include "components/pipe_geometry.hpp"
#include "engine/core/profiler.hpp"
#include "engine/core/scheduler.hpp"
#include "engine/core/world.hpp"
#include <memory>

namespace elbow {

// Adds the gas step's systems to `stage`, in order. The simplified model schedules no
// volume-fraction system. (The coupling's interval systems are stages of their own:
// engine/run/simulation.cpp.)
void add_gas_systems(Stage& stage, const GasSolverSettings& settings);

// Builds the grid from the pipe, sizes every gas component in `world`, sets the initial
// state (inlet boundary conditions applied) and the multigrid hierarchy; stores `settings`.
// The grid's cell size is settings.cell_size (options.cell_size is not used).
// Throws std::invalid_argument when the pipe cannot be gridded (gas_grid.hpp).
void init_gas_world(World& world, const PipeSystem& pipe, const GasSolverSettings& settings,
                    const FluidGridOptions& options);

// Pressure-drop stations of the monitor: one diameter inside each end of the pipe.
void set_gas_pressure_stations(World& world, const PipeSystem& pipe);

// A gas phase on its own (tests, bench_gas): a world, a profiler and the gas stage.
class GasRig {
public:
  GasRig(const PipeSystem& pipe, const GasSolverSettings& settings,
         const FluidGridOptions& options = FluidGridOptions{});
  GasRig(const GasRig&) = delete;
  GasRig& operator=(const GasRig&) = delete;

  // One gas step (clock advanced first); `graph` runs independent systems concurrently.
  const GasStepReport& step(bool graph = false);
  void steps(int n) {
    for (int k = 0; k < n; ++k)
      step();
  }

  World& world() { return *world_; }
  const World& world() const { return *world_; }
  const FluidGrid& grid() const { return world_->get<FluidGrid>(); }
  GasSolverSettings& settings() { return world_->get<GasSolverSettings>(); }
  GasVelocity& velocity() { return world_->get<GasVelocity>(); }
  const GasVelocity& velocity() const { return world_->get<GasVelocity>(); }
  GasPressure& pressure() { return world_->get<GasPressure>(); }
  const GasPressure& pressure() const { return world_->get<GasPressure>(); }
  GasVolumeFraction& volume_fraction() { return world_->get<GasVolumeFraction>(); }
  GasMomentumSource& source() { return world_->get<GasMomentumSource>(); }
  const GasTurbulence& turbulence() const { return world_->get<GasTurbulence>(); }
  const GasTurbulentEnergy& energy() const { return world_->get<GasTurbulentEnergy>(); }
  const GasDissipationRate& dissipation() const { return world_->get<GasDissipationRate>(); }
  const GasMonitor& monitor() const { return world_->get<GasMonitor>(); }
  const Stage& stage() const { return stage_; }
  const Profiler& profiler() const { return profiler_; }

private:
  std::unique_ptr<World> world_;
  Profiler profiler_;
  Stage stage_{"gas_step"};
};

} // namespace elbow
