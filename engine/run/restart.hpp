// SPDX-License-Identifier: MIT
// Restart files of a Simulation: its world and run-loop position written to, and read back
// from, an HDF5 restart file (engine/io/checkpoint.hpp), after checking that the file
// continues the same scene (engine/scene/restart_match.hpp).
#pragma once
#include "engine/io/checkpoint.hpp"
#include "engine/run/simulation.hpp"
#include <string>

namespace elbow {

void write_checkpoint(const Simulation& sim, const std::string& path);
// Restores the state into `sim` (built from `params`). Refuses (InputError, naming the
// file, or the --set/scene line of the first key that differs) a file from another scene,
// one whose content hash does not match, and inconsistent component sizes; a refused file
// leaves `sim` as it was.
void read_checkpoint(Simulation& sim, const Params& params, const std::string& path);

} // namespace elbow
