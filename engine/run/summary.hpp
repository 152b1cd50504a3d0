// SPDX-License-Identifier: MIT
// DIR/summary.json: scene, model, threads, steps, times, the per-system profile,
// particle counts, stability warnings and scene metrics (docs/outputs.md, "The summary").
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace elbow {

class Simulation;
struct RunResult;
struct RunOptions;

struct World;

// The monitored particle's figures (collisions, restitution, energy error, ...), also in
// summary.json's "metrics".
nlohmann::json scene_metrics(const World& world);
nlohmann::json make_summary(const Simulation& sim, const RunResult& result,
                            const RunOptions& options);
// Writes PATH.part then renames it, so a reader never sees half a file.
void write_json_atomically(const std::string& path, const nlohmann::json& j);

} // namespace elbow
