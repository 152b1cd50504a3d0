// SPDX-License-Identifier: MIT
// Does a restart file continue this scene? The scene's physics as canonical "key = value"
// lines (every resolved key except those declared restart_safe, which may change on
// restart: scene.duration, output.*, ...), the --set overrides it was loaded with, and the
// check that names the first key whose value differs from the restart file's.
#pragma once
#include "engine/io/checkpoint.hpp"
#include "engine/scene/params.hpp"
#include <string>

namespace elbow {

std::string restart_config(const Params& params);
// "key=value", one a line, in key order: a restart applies them again before its own.
std::string given_overrides(const Params& params);
// Throws InputError at the scene's (or --set's) line of the first key that differs from
// the file's, or naming a key only the file sets.
void check_restart_matches(const Params& params, const CheckpointHeader& header,
                           const std::string& path);

} // namespace elbow
