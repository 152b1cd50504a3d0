// SPDX-License-Identifier: MIT
#include "engine/run/simulation.hpp"
#include "engine/core/gas_stage.hpp"
#include "engine/scene/restart_match.hpp"
#include "engine/scene/scene_builder.hpp"
#include "systems/broadphase.hpp"
#include "systems/coupling/coupling_systems.hpp"
#include "systems/impact_monitor.hpp"
#include "systems/inlet.hpp"
#include "systems/integrator.hpp"
#include "systems/line_holdup.hpp"
#include "systems/outlet.hpp"
#include "systems/pair_contact.hpp"
#include "systems/probes.hpp"
#include "systems/reorder.hpp"
#include "systems/stability_guard.hpp"
#include "systems/wall_contact.hpp"
#include "systems/wall_wear.hpp"
#include <atomic>
#include <fmt/format.h>
#include <stdexcept>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

namespace elbow {

Simulation::Simulation(const Params& params) {
  BuiltScene built = build_scene(params, world_, team_);
  info_ = std::move(built.info);
  timestep_ = std::move(built.timestep);
  gas_cfl_ = std::move(built.gas_cfl);
  build_stages();
  check_schedule();
  resolved_config_ = params.resolved_toml();
  restart_config_ = restart_config(params);
  restart_overrides_ = given_overrides(params);
}

std::uint64_t Simulation::ticks_done() const {
  return info_.gas ? world_.get<GasClock>().step : world_.get<DemClock>().step;
}

double Simulation::time() const {
  return info_.gas ? world_.get<GasClock>().time : world_.get<DemClock>().time;
}

void Simulation::restore(World&& world, bool set_up) {
  world_ = std::move(world); // element-wise: the stages' component references stay valid
  set_up_ = set_up;
}

void Simulation::build_stages() {
  const bool coupled = world_.get<CouplingSettings>().enabled;
  if (info_.gas) {
    add_gas_systems(gas_, world_.get<GasSolverSettings>());
    gas_.build(world_, profiler_);
  }
  if (coupled) {
    close_.add(system_node<&coupling_close_interval>("coupling_close_interval"));
    if (world_.get<LineHoldup>().segments > 0) close_.add(system_node<&line_holdup>("line_holdup"));
    if (!world_.get<ProbeSet>().probes.empty())
      close_.add(system_node<&probe_gas_profile>("probe_gas_profile"));
    freeze_.add(system_node<&coupling_freeze_gas_field>("coupling_freeze_gas_field"));
    close_.build(world_, profiler_);
    freeze_.build(world_, profiler_);
    World& w = world_;
    coupling_initial_state(w.get<FluidGrid>(), w.get<CouplingSettings>(), w.get<ParticleState>(),
                           w.get<ParticleProperties>(), w.get<CellStencils>(),
                           w.get<CouplingAccumulator>(), w.get<GasDragCoefficient>(),
                           w.get<GasVolumeFraction>(), w.get<CouplingReport>());
    freeze_.run_sequential(); // the field of t = 0
  }
  if (!info_.dem) return; // gas-only scene: no DEM systems at all
  // Contact forces at t = 0, so the first half kick sees them.
  if (info_.wall_contacts) setup_.add(system_node<&wall_contact>("wall_contact"));
  if (info_.pair_contacts) {
    setup_.add(system_node<&broadphase>("broadphase"));
    setup_.add(system_node<&pair_contact>("pair_contact"));
  }
  step_.add(system_node<&integrate_kick_drift>("integrate_kick_drift"));
  // Probes see the drift velocity (before the second kick), so crossings are exact.
  if (world_.get<ProbeSet>().watching) step_.add(system_node<&probe_watch>("probe_watch"));
  if (!world_.get<ProbeSet>().probes.empty()) step_.add(system_node<&probe_sample>("probe_sample"));
  if (info_.wall_contacts) step_.add(system_node<&wall_contact>("wall_contact"));
  if (world_.get<WearSettings>().enabled) step_.add(system_node<&wall_wear>("wall_wear"));
  if (info_.pair_contacts) {
    step_.add(system_node<&broadphase>("broadphase"));
    step_.add(system_node<&pair_contact>("pair_contact"));
  }
  if (coupled) { // on the frozen gas field of the interval's start (docs/coupling.md)
    step_.add(system_node<&coupling_refresh>("coupling_refresh"));
    step_.add(system_node<&fluid_force>("fluid_force"));
  }
  step_.add(system_node<&integrate_kick>("integrate_kick"));
  step_.add(system_node<&stability_guard>("stability_guard"));
  if (info_.monitor) step_.add(system_node<&impact_monitor>("impact_monitor"));
  // Population changes last: forces of this step stay aligned with their particles.
  if (coupled) step_.add(system_node<&coupling_pay_leaving>("coupling_pay_leaving"));
  if (world_.get<Walls>().pipe) step_.add(system_node<&outlet_removal>("outlet_removal"));
  if (info_.inlet) step_.add(system_node<&inlet_insertion>("inlet_insertion"));
  if (info_.pair_contacts && world_.get<DemSettings>().reorder_interval > 0)
    step_.add(system_node<&reorder_particles>("reorder_particles"));
  setup_.build(world_, profiler_);
  step_.build(world_, profiler_);
}

// The declared schedule (docs/design.md, "The schedule"): with coupling.overlap the gas step
// runs beside the DEM's setup and sub-steps, so they must share no component one of them
// writes. Each tick writes the clocks apart: the DEM clock in advance(), the gas clock
// before the fork. A conflict is a bug in a system's signature or in the stage lists.
void Simulation::check_schedule() const {
  if (!world_.get<CouplingSettings>().overlap || !info_.dem || !info_.gas) return;
  for (const Stage* dem : {&setup_, &step_})
    if (const std::string why = overlap_conflict(gas_, *dem); !why.empty())
      throw std::logic_error(fmt::format("the gas step may not run beside the DEM's '{}' stage: {}",
                                         dem->name(), why));
}

bool Simulation::advance(std::uint64_t steps, StageOrder order) {
  const auto& settings = world_.get<DemSettings>();
  auto& clock = world_.get<DemClock>();
  if (!set_up_) {
    setup_.run(order);
    set_up_ = true;
  }
  for (std::uint64_t k = 0; k < steps; ++k) {
    clock.step += 1;
    clock.time = double(clock.step) * settings.dt;
    step_.run(order);
    if (world_.get<Diagnostics>().fatal) return false;
  }
  return true;
}

bool Simulation::advance_tick(StageOrder order) {
  if (!info_.gas) return advance(1, order);
  auto& gas_clock = world_.get<GasClock>();
  const double gas_dt = world_.get<GasSolverSettings>().dt;
  auto next_gas_step = [&] {
    gas_clock.step += 1;
    gas_clock.time = double(gas_clock.step) * gas_dt;
  };
  auto gas_failed = [&] {
    if (world_.get<GasMonitor>().non_finite == 0) return false;
    world_.get<Diagnostics>().fatal = true;
    return true;
  };
  if (!info_.dem) {
    next_gas_step();
    gas_.run(order);
    return !gas_failed();
  }
  // Time contract (docs/coupling.md): the DEM sub-steps of [t_k, t_k+1] run on the frozen gas
  // field of t_k. Without overlap the gas step to t_k+1 then takes their mean reaction;
  // with overlap it runs beside them (the DEM only reads the frozen copy and writes the
  // particle components and the DEM clock; the gas stage reads the gas clock: build_stages
  // checks that the two share nothing one writes) and takes the reaction of [t_k-1, t_k].
  bool dem_ok = true;
  if (world_.get<CouplingSettings>().overlap) {
    next_gas_step();
    // The DEM runs isolated: while it waits inside a loop of its own it cannot take up the
    // gas branch, so the thread that serves the team below never serves itself.
    std::atomic<bool> dem_started{false}, dem_done{false};
    tbb::parallel_invoke(
        [&] {
          tbb::this_task_arena::isolate([&] {
            dem_started.store(true, std::memory_order_release);
            struct Done {
              std::atomic<bool>& done;
              ~Done() { done.store(true, std::memory_order_release); }
            } done{dem_done};
            dem_ok = advance(info_.dem_steps_per_gas_step, order);
          });
        },
        [&] {
          gas_.run(order);
          if (dem_started.load(std::memory_order_acquire)) team_.serve(dem_done);
        });
    if (!dem_ok || gas_failed()) return false;
    close_.run(order);
  } else {
    if (!advance(info_.dem_steps_per_gas_step, order)) return false;
    close_.run(order);
    next_gas_step();
    gas_.run(order);
    if (gas_failed()) return false;
  }
  freeze_.run(order);
  return true;
}

ProgressStatus Simulation::progress_status() const {
  ProgressStatus st;
  if (info_.dem) st.particles = world_.get<ParticleState>().size();
  if (info_.gas && !world_.get<GasMonitor>().pressure_drop.empty())
    st.pressure_drop = world_.get<GasMonitor>().pressure_drop.back();
  return st;
}

double Simulation::tick_seconds() const {
  return info_.gas ? world_.get<GasSolverSettings>().dt : world_.get<DemSettings>().dt;
}

} // namespace elbow
