// SPDX-License-Identifier: MIT
// A simulation (docs/design.md, "The tick"): the world built from a validated
// scene (engine/scene/scene_builder.hpp), the stages the scene needs and nothing else, the
// profiler, and the tick that advances them. The run loop with its outputs is
// engine/run/run_loop.hpp.
#pragma once
#include "engine/core/profiler.hpp"
#include "engine/core/scheduler.hpp"
#include "engine/core/world.hpp"
#include "engine/run/progress.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/scene_info.hpp"
#include "engine/scene/timestep_check.hpp"
#include "systems/work_team.hpp"
#include <string>

namespace elbow {

class Simulation {
public:
  explicit Simulation(const Params& params); // throws InputError for inconsistent scenes
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances `steps` DEM steps without outputs (tests, studies); false on fatal trouble.
  bool advance(std::uint64_t steps, StageOrder order = StageOrder::declared);
  // One tick of the run loop: a DEM step, or (with gas) a gas step and its DEM sub-steps.
  bool advance_tick(StageOrder order = StageOrder::declared);
  double tick_seconds() const;
  // The simulated time at the end of the last tick (the gas clock's with gas, else the DEM's).
  double time() const;
  // What each progress line shows besides the time: particles in the pipe, pressure drop.
  ProgressStatus progress_status() const;
  const Stage& gas_stage() const { return gas_; }
  const SceneInfo& info() const { return info_; }
  World& world() { return world_; }
  const World& world() const { return world_; }
  const Profiler& profiler() const { return profiler_; }
  const Stage& setup_stage() const { return setup_; }
  const Stage& step_stage() const { return step_; }
  const Stage& coupling_close_stage() const { return close_; }
  const Stage& coupling_freeze_stage() const { return freeze_; }
  // The time-step assessment (`elbow check`); empty verdict if the scene has no particles.
  const TimestepReport& timestep_report() const { return timestep_; }
  // The gas CFL assessment; empty verdict without gas.
  const GasCflReport& gas_cfl_report() const { return gas_cfl_; }
  // Restart support (engine/io/checkpoint.hpp): run-loop ticks done (DEM steps, or gas steps
  // with gas), whether the t = 0 forces were computed, the scene's physics keys, and the
  // state taken from a restart file.
  std::uint64_t ticks_done() const;
  bool is_set_up() const { return set_up_; }
  // The scene as resolved TOML (every key, defaults included): recorded in the outputs.
  const std::string& resolved_config() const { return resolved_config_; }
  const std::string& restart_config_text() const { return restart_config_; }
  const std::string& restart_overrides() const { return restart_overrides_; }
  void restore(World&& world, bool set_up);

private:
  SceneInfo info_;
  TimestepReport timestep_;
  GasCflReport gas_cfl_;
  std::string resolved_config_, restart_config_, restart_overrides_;
  World world_;
  Profiler profiler_;
  Stage setup_{"setup"}, step_{"dem_step"}, gas_{"gas_step"};
  // The coupling's interval ends (engine/run/simulation.cpp advance_tick).
  Stage close_{"coupling_close"}, freeze_{"coupling_freeze"};
  bool set_up_ = false;
  // The DEM sub-steps' spinning team: the gas thread joins it once its step is done
  // (advance_tick; systems/work_team.hpp). Set into the settings of coupled, overlapped runs.
  WorkTeam team_;
  void build_stages();
  void check_schedule() const;
};

} // namespace elbow
