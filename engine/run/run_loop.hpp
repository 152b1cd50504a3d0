// SPDX-License-Identifier: MIT
// The run loop (docs/design.md, "Layers"): ticks a Simulation to its scene's duration and
// feeds the output sinks: particle snapshots, the gas series, restart files, the pipe
// surface, the probes and summary.json. Stops cleanly on trouble, on SIGINT/SIGTERM and on
// an output that cannot be written.
#pragma once
#include "engine/run/simulation.hpp"
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace elbow {

struct RunOptions {
  std::string out_dir;  // empty: no files written
  int threads = 0;      // recorded in the summary (the caller limits TBB)
  bool progress = true; // progress on stderr
  // `--schedule ordered|graph`: each stage's nodes in declared order (a topological order of
  // the derived graph), each system parallel inside, or independent nodes concurrently in
  // the flow graph. Declared order measured faster on 2 cores (README, Benchmarks); same
  // results either way.
  StageOrder order = StageOrder::declared;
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

// Runs `sim` from where it stands (t = 0, or a restored restart) to its scene's duration.
// Throws InputError when an output cannot be written (the summary, marked failed, is
// written if the folder allows).
RunResult run(Simulation& sim, const RunOptions& options);

} // namespace elbow
