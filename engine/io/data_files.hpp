// SPDX-License-Identifier: MIT
// Where the binary finds the files it ships with (the plot scripts, the studies' scenes):
// share/elbow beside it (the build folder, where CMake stages them) or one level up (an
// installed prefix: PREFIX/bin/elbow and PREFIX/share/elbow). Never the source folder, so a
// build or an install can be moved and the clone deleted (docs/outputs.md, "Installing").
#pragma once
#include <optional>
#include <stdexcept>
#include <string>

namespace elbow {

// The shipped file `relative` (e.g. "scripts/plot_probes.py"), or std::runtime_error naming
// the folders searched.
std::string data_file(const std::string& relative);

// For optional outputs (the plots): the file, or nothing after one line on stderr,
// "note: WHAT not written (why)".
std::optional<std::string> data_file_or_note(const std::string& relative, const std::string& what);

} // namespace elbow
