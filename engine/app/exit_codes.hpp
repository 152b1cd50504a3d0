// SPDX-License-Identifier: MIT
// Process exit codes of the `elbow` command, one table for the CLI, tests and docs.
#pragma once

namespace elbow {

enum ExitCode : int {
  exit_ok = 0,
  exit_runtime_error = 1,  // unexpected internal failure (a bug: please report)
  exit_bad_input = 2,      // scene file, --set, command line, CSV/HDF5 input, output folder
  exit_unstable = 3,       // the stability guard stopped a run (NaN/Inf, blow-up)
  exit_check_unstable = 4, // `elbow check`: verdict unstable (the run would be refused)
  exit_interrupted = 130,  // SIGINT/SIGTERM: stopped cleanly, summary says "interrupted"
};

} // namespace elbow
