// SPDX-License-Identifier: MIT
#include "engine/summary.hpp"
#include "engine/params.hpp"
#include "engine/simulation.hpp"
#include <cstdio>
#include <unistd.h>
#include <fmt/format.h>
#include <fstream>

namespace elbow {

namespace {
nlohmann::json particle_counts(const Simulation& sim) {
  const World& w = sim.world();
  const auto& c = w.get<ParticleCounts>();
  const auto& inlet = w.get<Inlet>();
  const bool pipe = w.get<Walls>().pipe.has_value();
  nlohmann::json j{{"inserted", c.inserted},
                   {"removed", c.removed_outlet + c.removed_inlet},
                   {"removed_outlet", c.removed_outlet},
                   {"removed_inlet", c.removed_inlet},
                   {"escaped", pipe ? c.escaped : w.get<Diagnostics>().escapes},
                   {"final", w.get<ParticleState>().size()}};
  if (inlet.enabled && pipe) {
    const double r = w.get<Walls>().pipe->radius;
    const double area = 3.141592653589793 * r * r;
    j["mass_flux_requested"] = inlet.mass_flux;
    j["mass_flux_achieved"] = c.insertion_time > 0 ? c.inserted_mass / (area * c.insertion_time) : 0.0;
    j["insertion_retries"] = inlet.placement_retries;
    j["insertion_deferred_steps"] = inlet.deferred_steps;
  }
  return j;
}
} // namespace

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
  if (w.get<ParticleCounts>().escaped > 0)
    warnings.push_back(fmt::format("{} particle(s) left the pipe through its wall (removed): the "
                                   "wall contact is too soft or the time step too large",
                                   w.get<ParticleCounts>().escaped));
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
  json gas;
  if (info.gas) {
    const auto& m = w.get<GasMonitor>();
    const auto& grid = w.get<FluidGrid>();
    const auto& gs = w.get<GasSolverSettings>();
    // Pressure drop: mean over the last fifth of the run (steady state), and its spread.
    double mean = 0, lo = 1e300, hi = -1e300;
    std::size_t from = m.pressure_drop.size() - m.pressure_drop.size() / 5, count = 0;
    for (std::size_t k = from; k < m.pressure_drop.size(); ++k, ++count) {
      mean += m.pressure_drop[k];
      lo = std::min(lo, m.pressure_drop[k]);
      hi = std::max(hi, m.pressure_drop[k]);
    }
    mean = count ? mean / double(count) : 0.0;
    gas = json{{"model", info.model},
               {"cells", grid.n_fluid},
               {"cell_size", grid.h},
               {"dt", gs.dt},
               {"steps", m.steps},
               {"dem_steps_per_gas_step", info.dem_steps_per_gas_step},
               {"poisson_iterations_mean", m.steps ? double(m.poisson_iterations) / double(m.steps) : 0.0},
               {"poisson_iterations_max", m.max_poisson_iterations},
               {"poisson_residual_max", m.max_poisson_residual},
               {"poisson_residual_last", m.last.poisson_residual},
               {"cfl_max", m.max_cfl},
               {"convective_substeps_max", m.max_convective_substeps},
               {"mass_imbalance_max", m.max_mass_imbalance},
               {"divergence_max", m.max_divergence},
               {"inlet_flux_last", m.last.inlet_flux},
               {"outlet_flux_last", m.last.outlet_flux},
               {"pressure_drop_Pa", mean},
               {"pressure_drop_spread_Pa", count ? hi - lo : 0.0},
               {"pressure_drop_stations_m", m.station_distance}};
    if (m.max_cfl > 1.0)
      warnings.push_back(fmt::format("gas CFL reached {:.3g}: convection was sub-stepped ({} sub-steps "
                                     "at most); a smaller gas.dt avoids the extra passes",
                                     m.max_cfl, m.max_convective_substeps));
    if (m.max_mass_imbalance > 1e-3)
      warnings.push_back(fmt::format("gas outlet flow differed from the inlet flow by {:.3g} % at "
                                     "some step; tighten gas.tolerance",
                                     100.0 * m.max_mass_imbalance));
  }
  return json{{"scene", info.name},
              {"scene_file", info.file},
              {"model", info.model},
              {"status", result.completed     ? "completed"
                         : result.interrupted ? "interrupted"
                                              : "failed"},
              {"failure", result.failure.empty() ? json() : json(result.failure)},
              {"checkpoint", result.checkpoint.empty() ? json() : json(result.checkpoint)},
              {"parallel_loops", w.get<DemSettings>().parallel.parallel_loops.load()},
              {"parallel_chunks_on_helper_threads",
               w.get<DemSettings>().parallel.helper_chunks.load()},
              {"threads", options.threads},
              {"steps", result.steps},
              {"dt", w.get<DemSettings>().dt},
              {"simulated_time", result.simulated_time},
              {"wall_time", result.wall_seconds},
              {"profile", profile},
              {"particles", particle_counts(sim)},
              {"stability",
               {{"nan", d.nan_count},
                {"overlap_warnings", d.overlap_warnings},
                {"max_overlap_ratio", d.max_overlap_ratio},
                {"escapes", d.escapes},
                {"wall_contact_overflow", w.get<WallContacts>().overflow},
                {"particle_steps", d.particle_steps},
                {"pipe_wall_queries_skipped", d.pipe_queries_skipped},
                {"events", events},
                {"warnings", warnings}}},
              {"metrics", sim.metrics()},
              {"gas", gas},
              {"timestep",
               ts.verdict.empty()
                   ? nlohmann::json()
                   : json{{"verdict", ts.verdict},
                          {"fraction_C", ts.fraction},
                          {"steps_per_collision", ts.steps_per_collision},
                          {"recommended_dt", ts.recommended_dt}}}};
}

void write_json_atomically(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path + ".part");
  out << j.dump(2) << "\n";
  out.close();
  if (!out) {
    ::unlink((path + ".part").c_str()); // a file only (never a folder in its way)
    throw InputError(fmt::format("{}: cannot write (disk full?)", path));
  }
  if (std::rename((path + ".part").c_str(), path.c_str()) != 0)
    throw InputError(fmt::format("{}: cannot rename into place", path));
}

} // namespace elbow
