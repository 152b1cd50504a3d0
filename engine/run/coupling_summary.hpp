// SPDX-License-Identifier: MIT
// The summary's "coupling" section: the coupling's settings and counters, and the
// steady-state checks over a window (particles in the pipe, outlet against inlet mass flux,
// momentum exchanged per gas step, and how exactly the gas received the particles' force).
#pragma once
#include "engine/core/world.hpp"
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace elbow {

// `window_start`: the first time the checks average over (the probes' window, or the second
// half of the run). Adds a warning when the outlet mass flux misses the inlet's by > 5 %.
nlohmann::json coupling_summary(const World& world, double window_start,
                                std::vector<std::string>& warnings);

} // namespace elbow
