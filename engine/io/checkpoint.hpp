// SPDX-License-Identifier: MIT
// Restart files (HDF5): every component whose state evolves, one group per component, so
// a continued run is bitwise identical to an uninterrupted one. Each component declares its
// fields once (components/fields.hpp), and one visit of them both writes and reads it, so
// the two directions cannot drift apart. The file records a format version, a hash of the
// scene's physics keys (keys declared restart_safe may differ) and a hash of its content;
// a mismatched, truncated or corrupted file is refused with an InputError (exit 2).
// The archive: engine/io/hdf5_archive.hpp.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace elbow {

struct World;

// 2: birth time, residence sums; 3: near-wall; 4: probe backflow; 5: the fields each
// component declares (components/fields.hpp), the worst overlap and energy growth included;
// 6: k and epsilon, and the k-epsilon floors among the gas limiter counts; 7: wall wear, the
// line holdup, the probes' t_start and t_start = "auto" watch; 8: the inlet's size classes (mass
// owed, next diameter and mass inserted per class), the probes' counts per class
inline constexpr std::int64_t checkpoint_format_version = 8;

// What a restart file says about itself, read without loading the state.
struct CheckpointHeader {
  std::int64_t format_version = 0;
  std::string scene_file;             // the scene it came from
  std::string restart_config;         // restart_config() of that scene
  std::vector<std::string> overrides; // the --set overrides of the saved run, in order
  std::uint64_t ticks = 0;            // run-loop ticks done
  double time = 0;                    // s
};

// What a restart file records beside the component state (the header's source).
struct CheckpointRecord {
  std::string scene_file;
  std::string restart_config; // restart_config() of the scene (engine/scene/restart_match.hpp)
  std::string overrides;      // given_overrides() of the scene
  std::uint64_t ticks = 0;    // run-loop ticks done
  double time = 0;            // s, at the end of the last tick
  bool set_up = false;        // whether the t = 0 contact forces were computed
};

// Writes the world's state to PATH atomically: PATH.part, fsync, rename, fsync of the
// folder. A crash at any point leaves the previous PATH intact. Throws InputError naming
// the file when it cannot be written (disk full, no permission).
void write_checkpoint(const World& world, const CheckpointRecord& record, const std::string& path);

// Reads the header; throws InputError if PATH is missing, not HDF5, truncated or not an
// Elbow restart file of this format version.
CheckpointHeader read_checkpoint_header(const std::string& path);

// Reads the state into `world` (built from the file's scene; the caller passes a copy, so a
// refused file leaves its world as it was) and returns CheckpointRecord::set_up. Refuses
// (InputError, naming the file) a content hash that does not match and inconsistent
// component sizes. Whether the file belongs to the scene is checked before, by
// check_restart_matches (engine/scene/restart_match.hpp).
bool read_checkpoint_state(World& world, const std::string& path);

} // namespace elbow
