// SPDX-License-Identifier: MIT
#include "engine/summary.hpp"
#include "engine/simulation.hpp"
#include <cstdio>
#include <fmt/format.h>
#include <fstream>

namespace elbow {

nlohmann::json make_summary(const Simulation& sim, const RunResult& result,
                            const RunOptions& options) {
  using nlohmann::json;
  const World& w = sim.world();
  const auto& d = w.get<Diagnostics>();
  json profile = json::array();
  for (const auto& e : sim.profiler().entries())
    profile.push_back({{"system", e.name}, {"calls", e.calls}, {"seconds", e.seconds}});
  json events = json::array();
  for (const auto& e : d.events)
    events.push_back({{"kind", e.kind},
                      {"particle_id", e.particle_id},
                      {"step", e.step},
                      {"time", e.time},
                      {"position", {e.position.x(), e.position.y(), e.position.z()}},
                      {"velocity", {e.velocity.x(), e.velocity.y(), e.velocity.z()}},
                      {"where", e.where},
                      {"value", e.value}});
  json warnings = json::array();
  if (d.escapes > 0)
    warnings.push_back(fmt::format("{} particle centre(s) crossed a wall: the contact is too soft "
                                   "for the impact speed; raise material.*.shear_modulus",
                                   d.escapes));
  if (d.overlap_warnings > 0)
    warnings.push_back(fmt::format("overlap above {:.3g} of the radius in {} contact-steps (max "
                                   "{:.3g}); raise the shear modulus or accept the overlap via "
                                   "dem.overlap_warning",
                                   w.get<DemSettings>().overlap_warning, d.overlap_warnings,
                                   d.max_overlap_ratio));
  const auto& ts = sim.timestep_report();
  if (!ts.verdict.empty() && ts.verdict != "ok")
    warnings.push_back(fmt::format("time step {}: {}; use dem.dt <= {:.3g} s", ts.verdict,
                                   ts.reason, ts.recommended_dt));
  if (!result.failure.empty()) warnings.push_back(result.failure);
  const auto& info = sim.info();
  return json{{"scene", info.name},
              {"scene_file", info.file},
              {"model", "dem"},
              {"status", result.completed ? "completed" : "failed"},
              {"threads", options.threads},
              {"steps", result.steps},
              {"dt", w.get<DemSettings>().dt},
              {"simulated_time", result.simulated_time},
              {"wall_time", result.wall_seconds},
              {"profile", profile},
              {"particles",
               {{"inserted", 0},
                {"removed", 0},
                {"escaped", d.escapes},
                {"final", w.get<ParticleState>().size()}}},
              {"stability",
               {{"nan", d.nan_count},
                {"overlap_warnings", d.overlap_warnings},
                {"max_overlap_ratio", d.max_overlap_ratio},
                {"escapes", d.escapes},
                {"events", events},
                {"warnings", warnings}}},
              {"metrics", sim.metrics()},
              {"timestep",
               ts.verdict.empty()
                   ? nlohmann::json()
                   : json{{"verdict", ts.verdict},
                          {"fraction_C", ts.fraction},
                          {"steps_per_collision", ts.steps_per_collision},
                          {"recommended_dt", ts.recommended_dt}}}};
}

void write_json_atomically(const std::string& path, const nlohmann::json& j) {
  {
    std::ofstream out(path + ".part");
    out << j.dump(2) << "\n";
  }
  std::rename((path + ".part").c_str(), path.c_str());
}

} // namespace elbow
