// SPDX-License-Identifier: MIT
// Restart files (HDF5): every component whose state evolves, one group per component, so
// a continued run is bitwise identical to an uninterrupted one. Each component has one
// function that both writes and reads it (engine/checkpoint.cpp, the component table), so
// the two directions cannot drift apart. The file records a format version, a hash of the
// scene's physics keys (keys declared restart_safe may differ) and a hash of its content;
// a mismatched, truncated or corrupted file is refused with an InputError (exit 2).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace elbow {

class Params;
class Simulation;

inline constexpr std::int64_t checkpoint_format_version =
    4; // 2: birth time, residence sums; 3: near-wall; 4: probe backflow

// The scene's physics as canonical "key = value" lines: every resolved key except those
// declared restart_safe (they may change on restart: scene.duration, output.*, ...).
std::string restart_config(const Params& params);
// The --set overrides the scene was loaded with ("key=value", one a line), which a restart
// applies again before its own.
std::string given_overrides(const Params& params);

// What a restart file says about itself, read without loading the state.
struct CheckpointHeader {
  std::int64_t format_version = 0;
  std::string scene_file;             // the scene it came from
  std::string restart_config;         // restart_config() of that scene
  std::vector<std::string> overrides; // the --set overrides of the saved run, in order
  std::uint64_t ticks = 0;            // run-loop ticks done
  double time = 0;                    // s
};

// Writes the simulation's state to PATH atomically: PATH.part, fsync, rename, fsync of the
// folder. A crash at any point leaves the previous PATH intact. Throws InputError naming
// the file when it cannot be written (disk full, no permission).
void write_checkpoint(const Simulation& sim, const std::string& path);

// Reads the header; throws InputError if PATH is missing, not HDF5, truncated or not an
// Elbow restart file of this format version.
CheckpointHeader read_checkpoint_header(const std::string& path);

// Restores the state into `sim` (built from `params`). Refuses (InputError, naming the
// file, or the --set/scene line of the first key that differs) a file from another scene,
// one whose content hash does not match, and inconsistent component sizes.
void read_checkpoint(Simulation& sim, const Params& params, const std::string& path);

} // namespace elbow
