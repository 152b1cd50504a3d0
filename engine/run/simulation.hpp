// SPDX-License-Identifier: MIT
// A simulation: the world built from a validated scene, the stages the scene needs
// (and nothing else), the profiler, and the run loop with outputs.
#pragma once
#include "engine/core/profiler.hpp"
#include "engine/core/scheduler.hpp"
#include "engine/core/world.hpp"
#include "engine/run/progress.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/timestep_check.hpp"
#include "systems/work_team.hpp"
#include <nlohmann/json.hpp>
#include <string>

namespace elbow {

struct SceneInfo {
  std::string file, name;
  double duration = 1.0;
  double snapshot_interval = 0;
  double impact_speed = 0;   // largest expected impact speed (check)
  std::string impact_source; // where impact_speed comes from
  bool pair_contacts = false;
  bool wall_contacts = false;
  bool monitor = false;
  bool inlet = false;
  bool dem = false; // particles or an inlet: DEM stages are built
  bool gas = false; // gas.model != "none"
  std::string model = "dem";
  std::uint64_t dem_steps_per_gas_step = 0;
};

struct RunOptions {
  std::string out_dir;  // empty: no files written
  int threads = 0;      // recorded in the summary (the caller limits TBB)
  bool progress = true; // progress on stderr
  // Run each stage's nodes in declared order (a topological order of the derived graph),
  // each system parallel inside, instead of letting independent nodes run concurrently
  // in the flow graph. Measured faster on 2 cores (README, Benchmarks); same results.
  bool sequential = true;
  bool plots = true;                  // PNG plots of probes (needs python3-matplotlib)
  std::string command_line;           // as typed, recorded in summary.json
  std::vector<std::string> overrides; // every --set, as typed
  // Restart files: every `checkpoint_every` s of simulated time (0: none), at the end, and on
  // SIGINT/SIGTERM, to `checkpoint_path` (default OUT/checkpoint.h5).
  double checkpoint_every = 0;
  std::string checkpoint_path;
  // A restarted run: the snapshot file of the run it continues, whose snapshots up to the
  // restart time are carried into this run's file (empty: none).
  std::string continued_snapshots;
};

struct RunResult {
  bool completed = false;
  bool interrupted = false; // stopped by SIGINT/SIGTERM between ticks (state is consistent)
  std::uint64_t steps = 0;
  double simulated_time = 0, wall_seconds = 0;
  std::string failure;    // why the run stopped early
  bool unstable = false;  // the stability guard stopped it (NaN/Inf, runaway speed)
  std::string checkpoint; // the last restart file written, if any
  nlohmann::json summary;
};

class Simulation {
public:
  explicit Simulation(const Params& params); // throws InputError for inconsistent scenes
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  RunResult run(const RunOptions& options);
  // Advances `steps` DEM steps without outputs (tests, studies); false on fatal trouble.
  bool advance(std::uint64_t steps, bool sequential = true);
  // One tick of the run loop: a DEM step, or (with gas) a gas step and its DEM sub-steps.
  bool advance_tick(bool sequential = true);
  double tick_seconds() const;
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
  // Scene metrics (collisions, restitution, energy error, ...), also in summary.json.
  nlohmann::json metrics() const;
  // The time-step assessment (`elbow check`); empty verdict if the scene has no particles.
  const TimestepReport& timestep_report() const { return timestep_; }
  // The gas CFL assessment; empty verdict without gas.
  const GasCflReport& gas_cfl_report() const { return gas_cfl_; }
  // Restart support (engine/io/checkpoint.hpp): run-loop ticks done (DEM steps, or gas steps
  // with gas), whether the t = 0 forces were computed, the scene's physics keys, and the
  // state taken from a restart file.
  std::uint64_t ticks_done() const;
  bool is_set_up() const { return set_up_; }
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
  void build_world(const Params& params);
  void build_stages();
  void build_gas(const Params& params);
  void set_impact_speed(const Params& params, double initial_speed);
  void build_pipe_and_inlet(const Params& params, std::uint16_t wall_material,
                            std::uint16_t particle_material);
};

} // namespace elbow
