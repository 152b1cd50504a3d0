// SPDX-License-Identifier: MIT
// What an engineer came for, printed at the end of `elbow run` before the profiler table:
// particle counts, mass flux, probes (crossings, where the rope is), pressure drop,
// monitored-particle metrics and every file written. Made from summary.json alone, so the
// screen and the file never disagree.
#pragma once
#include "engine/scene/scene_info.hpp"
#include <nlohmann/json.hpp>
#include <string>

namespace elbow {

// `info`: which phases the run has (its particle lines show only with a DEM), from the
// Simulation rather than guessed from which keys the summary holds.
std::string run_report(const nlohmann::json& summary, const SceneInfo& info);

// Which steps the run took, of which stage: "6000 gas steps of 0.0005 s (600000 DEM steps of
// 5e-06 s)", "600000 DEM steps of 5e-06 s" or "2000 gas steps of 0.0005 s".
std::string steps_text(const nlohmann::json& summary);

} // namespace elbow
