// SPDX-License-Identifier: MIT
// The output folder of a run, checked before anything is written: every filesystem
// problem is one InputError line (exit 2) naming the folder, and nothing is created.
#pragma once
#include <string>

namespace elbow {

// Makes DIR ready for a run's outputs. Refuses: DIR exists and is not a folder; DIR holds
// files and neither `force` (overwrite) nor `continuing` (a restart continuing the run
// whose outputs are there) is set; DIR cannot be created or written (read-only, /proc, ...).
// With `force` (and not continuing), the files the earlier run's summary.json lists are
// removed first, so that none is left stale; other files in DIR are left alone.
void prepare_output_dir(const std::string& dir, bool force, bool continuing);

} // namespace elbow
