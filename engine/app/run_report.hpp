// SPDX-License-Identifier: MIT
// What an engineer came for, printed at the end of `elbow run` before the profiler table:
// particle counts, mass flux, probes (crossings, where the rope is), pressure drop,
// monitored-particle metrics and every file written. Made from summary.json alone, so the
// screen and the file never disagree.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace elbow {

std::string run_report(const nlohmann::json& summary);

// Which steps the run took, of which stage: "6000 gas steps of 0.0005 s (600000 DEM steps of
// 5e-06 s)", "600000 DEM steps of 5e-06 s" or "2000 gas steps of 0.0005 s".
std::string steps_text(const nlohmann::json& summary);

} // namespace elbow
