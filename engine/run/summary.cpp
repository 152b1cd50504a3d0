// SPDX-License-Identifier: MIT
#include "engine/run/summary.hpp"
#include "engine/io/gas_loss.hpp"
#include "engine/io/wear_output.hpp"
#include "engine/run/coupling_summary.hpp"
#include "engine/run/flow_regime.hpp"
#include "engine/run/pressure_breakdown.hpp"
#include "engine/run/run_loop.hpp"
#include "engine/run/run_warnings.hpp"
#include "engine/run/simulation.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/timestep_check.hpp"
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <unistd.h>

namespace elbow {
namespace {

nlohmann::json vec_json(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

nlohmann::json loss_breakdown_json(const GasLossBreakdown& b) {
  nlohmann::json sections = nlohmann::json::array();
  for (const GasSectionBalance& s : b.sections)
    sections.push_back({{"name", s.name},
                        {"s_begin_m", s.s_begin},
                        {"s_end_m", s.s_end},
                        {"p_in_Pa", s.p_in},
                        {"p_out_Pa", s.p_out},
                        {"pressure_drop_Pa", s.p_in - s.p_out},
                        {"friction_blasius_Pa", s.friction_blasius},
                        {"hydrostatic_Pa", s.hydrostatic},
                        {"excess_loss_Pa", s.excess_loss},
                        {"wall_shear_axial_N", s.wall_shear_axial},
                        {"wall_shear_along_flow_N", s.wall_shear_along_flow},
                        {"momentum_along_flow_N", s.momentum_along_flow},
                        {"end_pressure_force_N", vec_json(s.end_pressure)},
                        {"wall_pressure_force_N", vec_json(s.wall_pressure)},
                        {"wall_shear_force_N", vec_json(s.wall_shear)},
                        {"weight_N", vec_json(s.weight)},
                        {"momentum_flux_change_N", vec_json(s.momentum_change)},
                        {"residual_N", vec_json(s.residual)}});
  nlohmann::json bends = nlohmann::json::array();
  for (const BendLoss& bend : b.bends)
    bends.push_back({{"name", bend.name},
                     {"excess_loss_Pa", bend.excess_loss},
                     {"loss_coefficient", bend.loss_coefficient},
                     {"equivalent_length_m", bend.equivalent_length},
                     {"equivalent_length_D", bend.equivalent_length / (2.0 * b.pipe_radius)}});
  return {{"sections", sections},
          {"bends", bends},
          {"bulk_velocity_m_s", b.bulk_velocity},
          {"dynamic_pressure_Pa", b.dynamic_pressure},
          {"reynolds", b.reynolds},
          {"blasius_gradient_Pa_m", b.blasius_gradient},
          {"total_drop_Pa", b.total_drop},
          {"station_drop_Pa", b.station_drop},
          {"station_length_m", b.station_length},
          {"station_friction_blasius_Pa", b.station_friction},
          {"station_hydrostatic_Pa", b.station_hydrostatic},
          {"bend_loss_coefficient", b.bend_loss_coefficient}};
}

// The pipe's cross-section, m^2.
double pipe_area(const PipeSystem& pipe) {
  return std::numbers::pi * pipe.radius * pipe.radius;
}

// The inlet's size classes, each with the mass share asked for and the one inserted
// (docs/outputs.md, "particles").
nlohmann::json inlet_size_summary(const Inlet& inlet, const ParticleCounts& c) {
  const SizeDistribution& s = inlet.sizes;
  nlohmann::json classes = nlohmann::json::array();
  for (std::size_t k = 0; k < s.classes(); ++k)
    classes.push_back(
        {{"diameter_m", class_diameter(s, k)},
         {"diameter_range_m", {s.diameter_lo[k], s.diameter_hi[k]}},
         {"mass_fraction", s.mass_fraction[k]},
         {"mass_fraction_inserted",
          c.inserted_mass > 0 ? nlohmann::json(inlet.class_inserted_mass[k] / c.inserted_mass)
                              : nlohmann::json()},
         {"inserted_kg", inlet.class_inserted_mass[k]}});
  nlohmann::json j{{"distribution", s.continuous() ? "rosin_rammler" : "list"},
                   {"sauter_mean_diameter_m", sauter_mean_diameter(s)},
                   {"smallest_diameter_m", smallest_diameter(s)},
                   {"largest_diameter_m", largest_diameter(s)},
                   {"classes", classes}};
  if (s.continuous()) {
    j["rosin_rammler_diameter_m"] = s.rosin_rammler_diameter;
    j["rosin_rammler_spread"] = s.rosin_rammler_spread;
  }
  return j;
}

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
    const double area = pipe_area(*w.get<Walls>().pipe);
    j["mass_flux_requested"] = inlet.mass_flux;
    j["mass_flux_achieved"] =
        c.insertion_time > 0 ? c.inserted_mass / (area * c.insertion_time) : 0.0;
    if (inlet.sizes.classes() > 1 || inlet.sizes.continuous()) // a size distribution
      j["sizes"] = inlet_size_summary(inlet, c);
    j["insertion_retries"] = inlet.placement_retries;
    j["insertion_deferred_steps"] = inlet.deferred_steps;
    // Insertion to the outlet face, over the particles that left by the outlet.
    const double n = double(c.removed_outlet);
    const double mean = n > 0 ? c.residence_sum / n : 0.0;
    j["residence_time"] = {{"count", c.removed_outlet}}; // no figures before the first one left
    if (n > 0) {
      j["residence_time"]["mean"] = mean;
      j["residence_time"]["std"] = std::sqrt(std::max(0.0, c.residence_sum_sq / n - mean * mean));
      j["residence_time"]["max"] = c.residence_max;
    }
  }
  return j;
}

// The figures a conveying line is sized with (docs/outputs.md, "line"): the solids and gas
// rates, the mass loading ratio mu = m_s / m_g and the Froude number U / sqrt(g D) of the
// superficial gas velocity. Requested rates: the inlet's mass flux and gas.inlet_velocity
// over the pipe's cross-section (the achieved solids rate beside it). Null where the scene
// has no pipe with gas, or no inlet.
nlohmann::json line_figures(const Simulation& sim) {
  const World& w = sim.world();
  const SceneInfo& info = sim.info();
  if (!w.get<Walls>().pipe || !info.gas) return nlohmann::json();
  const double d = 2.0 * w.get<Walls>().pipe->radius, area = pipe_area(*w.get<Walls>().pipe);
  const auto& gas = w.get<GasSolverSettings>();
  const double g = w.get<DemSettings>().gravity.norm();
  const double gas_volume = gas.inlet_velocity * area, gas_mass = gas.density * gas_volume;
  nlohmann::json j{
      {"diameter_m", d},
      {"gas_velocity_m_s", gas.inlet_velocity},
      {"gas_volume_flow_m3_h", 3600.0 * gas_volume},
      {"gas_mass_flow_kg_h", 3600.0 * gas_mass},
      {"froude", g > 0 ? nlohmann::json(gas.inlet_velocity / std::sqrt(g * d)) : nlohmann::json()}};
  const auto& inlet = w.get<Inlet>();
  const auto& c = w.get<ParticleCounts>();
  if (inlet.enabled) {
    const double solids = inlet.mass_flux * area;
    const double achieved = c.insertion_time > 0 ? c.inserted_mass / c.insertion_time : 0.0;
    j["solids_rate_kg_h"] = 3600.0 * solids;
    j["solids_rate_achieved_kg_h"] = 3600.0 * achieved;
    j["mass_loading"] = gas_mass > 0 ? nlohmann::json(solids / gas_mass) : nlohmann::json();
  }
  return j;
}

// Each stage's step and count (docs/outputs.md): a tick of the run loop is a DEM step, or
// with gas one gas step and its DEM sub-steps.
nlohmann::json time_steps(const Simulation& sim, const RunResult& result) {
  const SceneInfo& info = sim.info();
  const World& w = sim.world();
  nlohmann::json t = nlohmann::json::object();
  const std::uint64_t sub = info.gas ? info.dem_steps_per_gas_step : 1;
  if (info.dem) t["dem"] = {{"dt", w.get<DemSettings>().dt}, {"steps", result.steps * sub}};
  if (info.gas) t["gas"] = {{"dt", w.get<GasSolverSettings>().dt}, {"steps", result.steps}};
  t["tick"] = !info.gas  ? "one DEM step"
              : info.dem ? fmt::format("one gas step and its {} DEM steps", sub)
                         : "one gas step";
  return t;
}

} // namespace

nlohmann::json scene_metrics(const World& world) {
  nlohmann::json m = nlohmann::json::object();
  const auto& monitor = world.get<ImpactMonitor>();
  const auto& props = world.get<ParticleProperties>();
  if (monitor.enabled && props.size() > 0) {
    const double diameter = 2.0 * props.radius[0];
    m["collisions"] = monitor.collisions.size();
    m["max_overlap_m"] = monitor.max_overlap;
    m["max_overlap_percent_of_diameter"] = 100.0 * monitor.max_overlap / diameter;
    if (!monitor.collisions.empty()) {
      const Collision& c = monitor.collisions.front();
      const bool ended = c.t_end > c.t_begin;
      m["first_collision"] = {
          {"t_begin", c.t_begin},
          {"t_end", ended ? nlohmann::json(c.t_end) : nlohmann::json()},
          {"duration", ended ? nlohmann::json(c.t_end - c.t_begin) : nlohmann::json()},
          {"speed_in", c.speed_in},
          {"speed_out", ended ? nlohmann::json(c.speed_out) : nlohmann::json()},
          {"restitution",
           ended && c.speed_in > 0 ? nlohmann::json(c.speed_out / c.speed_in) : nlohmann::json()},
          {"max_overlap_m", c.max_overlap}};
    }
    if (monitor.plane_enabled) {
      const double initial = monitor.initial_speed;
      double err = 0;
      for (double v : monitor.crossing_speeds)
        err = std::max(err, std::abs(v - initial));
      m["plane_crossings"] = monitor.crossing_speeds.size();
      m["energy_error_percent"] = initial > 0 ? 100.0 * err / initial : 0.0;
    }
  }
  return m;
}

namespace {

nlohmann::json profile_json(const Profiler& profiler) {
  nlohmann::json profile = nlohmann::json::array();
  for (const auto& e : profiler.entries())
    profile.push_back({{"system", e.name}, {"calls", e.calls}, {"seconds", e.seconds}});
  return profile;
}

nlohmann::json events_json(const Diagnostics& d) {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : d.events)
    events.push_back({{"kind", e.kind},
                      {"particle_id", e.particle_id},
                      {"step", e.step},
                      {"time", e.time},
                      {"position", vec_json(e.position)},
                      {"velocity", vec_json(e.velocity)},
                      {"where", e.where},
                      {"value", e.value}});
  return events;
}

// The gas figures (docs/outputs.md, "gas"): solver counters, the pressure drop over the
// last fifth of the run (steady state) and its spread, the loss breakdown.
nlohmann::json gas_json(const World& w, const SceneInfo& info) {
  using nlohmann::json;
  const auto& m = w.get<GasMonitor>();
  const auto& grid = w.get<FluidGrid>();
  const auto& gs = w.get<GasSolverSettings>();
  double mean = 0, lo = 1e300, hi = -1e300;
  std::size_t from = m.pressure_drop.size() - m.pressure_drop.size() / 5, count = 0;
  for (std::size_t k = from; k < m.pressure_drop.size(); ++k, ++count) {
    mean += m.pressure_drop[k];
    lo = std::min(lo, m.pressure_drop[k]);
    hi = std::max(hi, m.pressure_drop[k]);
  }
  mean = count ? mean / double(count) : 0.0;
  json gas{
      {"model", std::string(model_name(info))},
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
      {"pressure_drop_stations_m", m.station_distance},
      {"limiters",
       {{"nu_t_cap", m.limiters.nu_t_cap},
        {"wall_distance_floor", m.limiters.wall_distance_floor},
        {"log_law_floor", m.limiters.log_law_floor},
        {"k_floor", m.limiters.k_floor},
        {"epsilon_floor", m.limiters.epsilon_floor}}}};
  if (w.get<Walls>().pipe && grid.periodic_axis < 0) {
    gas["loss_breakdown"] =
        loss_breakdown_json(gas_loss_breakdown(grid, gs, *w.get<Walls>().pipe, w.get<GasVelocity>(),
                                               w.get<GasPressure>(), w.get<GasTurbulence>()));
    // With particles the pressure field carries their reaction too: the "excess" loss and
    // the bend's K are then not the gas's own (a K of 1.0 is no bend coefficient).
    gas["loss_breakdown"]["includes_solids"] = info.dem;
    if (info.dem)
      gas["loss_breakdown"]["note"] =
          "coupled run: the pressures, the excess loss and bend_loss_coefficient include the "
          "solids' reaction on the gas; run the scene with inlet.mass_flux = 0 for the gas's "
          "own bend loss";
  }
  return gas;
}

// The coupling's checks average over the probes' window (the earliest t_start), or the
// second half of the run without probes.
double steady_window(const World& w, double simulated_time) {
  double window = 0.5 * simulated_time;
  const auto& probes = w.get<ProbeSet>().probes;
  if (!probes.empty()) {
    window = probes.front().t_start;
    for (const Probe& p : probes)
      window = std::min(window, p.t_start);
  }
  return window;
}

nlohmann::json coupling_json(const World& w, double simulated_time,
                             std::vector<std::string>& warnings) {
  return coupling_summary(w, steady_window(w, simulated_time), warnings);
}

nlohmann::json stability_json(const World& w, const RunNotes& said) {
  using nlohmann::json;
  const auto& d = w.get<Diagnostics>();
  return json{
      {"nan", d.nan_count},
      {"overlap_warnings", d.overlap_warnings},
      {"max_overlap_ratio", d.max_overlap_ratio},
      {"escapes", d.escapes},
      {"worst_overlap", d.worst_overlap.kind.empty()
                            ? json()
                            : json{{"ratio", d.worst_overlap.value},
                                   {"particle_id", d.worst_overlap.particle_id},
                                   {"where", d.worst_overlap.where},
                                   {"step", d.worst_overlap.step},
                                   {"time", d.worst_overlap.time},
                                   {"speed", d.worst_overlap.velocity.norm()}}},
      {"energy_growth", w.get<DemSettings>().closed_elastic ? json(d.max_energy_growth) : json()},
      {"wall_contact_overflow", w.get<WallContacts>().overflow},
      {"particle_steps", d.particle_steps},
      {"pipe_wall_queries_skipped", d.pipe_queries_skipped},
      {"events", events_json(d)},
      {"warnings", said.warnings},
      {"notes", said.notes}};
}

nlohmann::json timestep_json(const TimestepReport& ts) {
  if (ts.verdict.empty()) return nlohmann::json();
  return {{"verdict", ts.verdict},
          {"particle_radius_m", ts.radius},
          {"fraction_C", ts.fraction},
          {"impact_speed", ts.impact_speed},
          {"impact_speed_from", ts.impact_source},
          {"predicted_overlap_ratio", ts.overlap_ratio},
          {"steps_per_collision", ts.steps_per_collision},
          {"recommended_dt", ts.recommended_dt}};
}

const char* status_name(const RunResult& result) {
  return result.completed     ? "completed"
         : result.interrupted ? "interrupted"
         : result.unstable    ? "unstable"
                              : "failed";
}

} // namespace

nlohmann::json make_summary(const Simulation& sim, const RunResult& result,
                            const RunOptions& options) {
  using nlohmann::json;
  const World& w = sim.world();
  const SceneInfo& info = sim.info();
  // The warnings in the order they are read: the DEM's, the run's failure, the gas's, the
  // coupling's (engine/run/run_warnings.hpp).
  RunNotes said = dem_run_notes(w, sim.timestep_report(), sim.gas_cfl_report());
  if (!result.failure.empty()) said.warnings.push_back(result.failure);
  const json gas = info.gas ? gas_json(w, info) : json();
  if (info.gas) add_gas_warnings(w.get<GasMonitor>(), said.warnings);
  const json coupling = w.get<CouplingSettings>().enabled
                            ? coupling_json(w, result.simulated_time, said.warnings)
                            : json();
  const json conveying =
      w.get<CouplingSettings>().enabled
          ? conveying_json(w, steady_window(w, result.simulated_time), said.warnings)
          : json();
  const auto& parallel = w.get<DemSettings>().parallel;
  return json{
      {"scene", info.name},
      {"scene_file", info.file},
      {"command", options.command_line},
      {"overrides", options.overrides},
      {"model", std::string(model_name(info))},
      {"status", status_name(result)},
      {"failure", result.failure.empty() ? json() : json(result.failure)},
      {"checkpoint", result.checkpoint.empty() ? json() : json(result.checkpoint)},
      {"parallel_loops", parallel.parallel_loops.load()},
      {"parallel_chunks_on_helper_threads", parallel.helper_chunks.load()},
      {"threads", options.threads},
      {"ticks", result.steps},
      {"time_steps", time_steps(sim, result)},
      {"simulated_time", result.simulated_time},
      {"wall_time", result.wall_seconds},
      {"profile", profile_json(sim.profiler())},
      {"particles", particle_counts(sim)},
      {"stability", stability_json(w, said)},
      {"metrics", scene_metrics(w)},
      {"gas", gas},
      {"line", line_figures(sim)},
      {"wear", w.get<WearSettings>().enabled
                   ? wear_json(*w.get<Walls>().pipe, w.get<PipeWallCells>(), w.get<WallWear>(),
                               w.get<WearSettings>(), result.simulated_time)
                   : json()},
      {"coupling", coupling},
      {"conveying", conveying},
      {"pressure_breakdown", gas.is_object() && gas.contains("loss_breakdown")
                                 ? pressure_breakdown_json(gas["loss_breakdown"], conveying,
                                                           pipe_area(*w.get<Walls>().pipe))
                                 : json()},
      {"flow_regime", conveying.is_object() ? conveying["flow_regime"] : json()},
      {"timestep", timestep_json(sim.timestep_report())}};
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
