// SPDX-License-Identifier: MIT
#include "engine/run/summary.hpp"
#include "engine/io/gas_loss.hpp"
#include "engine/run/coupling_summary.hpp"
#include "engine/run/simulation.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/particle_fit.hpp"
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
                        {"end_pressure_force_N", vec_json(s.end_pressure)},
                        {"wall_pressure_force_N", vec_json(s.wall_pressure)},
                        {"wall_shear_force_N", vec_json(s.wall_shear)},
                        {"weight_N", vec_json(s.weight)},
                        {"momentum_flux_change_N", vec_json(s.momentum_change)},
                        {"residual_N", vec_json(s.residual)}});
  return {{"sections", sections},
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

} // namespace

namespace {
// The pipe's cross-section, m^2.
double pipe_area(const PipeSystem& pipe) {
  return std::numbers::pi * pipe.radius * pipe.radius;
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

nlohmann::json summary_fields(const Simulation& sim, const RunResult& result,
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
  const auto& inlet = w.get<Inlet>();
  const auto& counts = w.get<ParticleCounts>();
  if (inlet.enabled && w.get<Walls>().pipe && counts.insertion_time > 0) {
    // Short by more than 1 % (and by more than the one particle still owed): say so.
    const double r = w.get<Walls>().pipe->radius, area = 3.141592653589793 * r * r;
    const double requested = inlet.mass_flux * area * counts.insertion_time;
    const double particle =
        inlet.density * 4.0 / 3.0 * 3.141592653589793 * std::pow(inlet.particle_radius, 3);
    const double short_by = requested - counts.inserted_mass;
    if (short_by > 0.01 * requested && short_by > particle)
      warnings.push_back(fmt::format(
          "the inlet delivered {:.4g} of the requested {:.4g} kg/(m^2 s) ({:.1f} % short): random "
          "insertion jams near a solids fraction of {:g} at the inlet face, {:.4g} kg/(m^2 s) at "
          "inlet.velocity = {:g} m/s; lower inlet.mass_flux or raise inlet.velocity",
          counts.inserted_mass / (area * counts.insertion_time), inlet.mass_flux,
          100.0 * short_by / requested, random_insertion_jamming,
          random_insertion_jamming * inlet.density * inlet.velocity, inlet.velocity));
  }
  if (w.get<ParticleCounts>().escaped > 0)
    warnings.push_back(fmt::format("{} particle(s) left the pipe through its wall (removed): the "
                                   "wall contact is too soft or the time step too large",
                                   w.get<ParticleCounts>().escaped));
  if (d.escapes > 0)
    warnings.push_back(fmt::format("{} particle centre(s) crossed a wall: the contact is too soft "
                                   "for the impact speed; raise material.*.shear_modulus",
                                   d.escapes));
  if (d.overlap_warnings > 0) {
    const auto& o = d.worst_overlap;
    warnings.push_back(fmt::format(
        "overlap above {:.3g} % of the diameter (dem.overlap_warning) in {} contact-steps, worst "
        "{:.3g} % (particle {} on {} at t = {:.6g} s, {:.3g} m/s); raise the shear modulus or "
        "accept the overlap via dem.overlap_warning",
        overlap_percent_of_diameter(w.get<DemSettings>().overlap_warning), d.overlap_warnings,
        overlap_percent_of_diameter(o.value), o.particle_id, o.where, o.time, o.velocity.norm()));
  }
  if (d.max_energy_growth > w.get<DemSettings>().energy_growth_limit)
    warnings.push_back(fmt::format("energy grew by {:.3g} % of the kinetic energy in a closed "
                                   "elastic scene: the time step is too large; reduce dem.dt "
                                   "(`elbow check`)",
                                   100.0 * d.max_energy_growth));
  const auto& ts = sim.timestep_report();
  if (!ts.verdict.empty() && ts.verdict != "ok")
    warnings.push_back(ts.dt_limited ? fmt::format("elbow check: {}: {}; use dem.dt <= {:.3g} s",
                                                   ts.verdict, ts.reason, ts.recommended_dt)
                                     : fmt::format("elbow check: {}: {}", ts.verdict, ts.reason));
  json notes = json::array(); // said once: not a fault, but what a setting costs
  if (!ts.note.empty()) notes.push_back(ts.note);
  if (!sim.gas_cfl_report().note.empty()) notes.push_back(sim.gas_cfl_report().note);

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
    gas = json{
        {"model", info.model},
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
          {"log_law_floor", m.limiters.log_law_floor}}}};
    if (w.get<Walls>().pipe && grid.periodic_axis < 0) {
      gas["loss_breakdown"] = loss_breakdown_json(
          gas_loss_breakdown(grid, gs, *w.get<Walls>().pipe, w.get<GasVelocity>(),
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
    if (m.max_cfl > gas_accuracy_cfl)
      warnings.push_back(
          fmt::format("gas CFL reached {:.3g} (> {:g}): convection was sub-stepped ({} "
                      "sub-steps at most) and the flow depends on gas.dt; reduce gas.dt",
                      m.max_cfl, gas_accuracy_cfl, m.max_convective_substeps));
    if (m.max_mass_imbalance > 1e-3)
      warnings.push_back(fmt::format("gas outlet flow differed from the inlet flow by {:.3g} % at "
                                     "some step; tighten gas.tolerance",
                                     100.0 * m.max_mass_imbalance));
  }
  json coupling;
  if (w.get<CouplingSettings>().enabled) {
    double window = 0.5 * result.simulated_time;
    const auto& probes = w.get<ProbeSet>().probes;
    if (!probes.empty()) {
      window = probes.front().t_start;
      for (const Probe& p : probes)
        window = std::min(window, p.t_start);
    }
    std::vector<std::string> said;
    coupling = coupling_summary(w, window, said);
    for (auto& x : said)
      warnings.push_back(x);
  }
  return json{
      {"scene", info.name},
      {"scene_file", info.file},
      {"command", options.command_line},
      {"overrides", options.overrides},
      {"model", info.model},
      {"status", result.completed     ? "completed"
                 : result.interrupted ? "interrupted"
                 : result.unstable    ? "unstable"
                                      : "failed"},
      {"failure", result.failure.empty() ? json() : json(result.failure)},
      {"checkpoint", result.checkpoint.empty() ? json() : json(result.checkpoint)},
      {"parallel_loops", w.get<DemSettings>().parallel.parallel_loops.load()},
      {"parallel_chunks_on_helper_threads", w.get<DemSettings>().parallel.helper_chunks.load()},
      {"threads", options.threads},
      {"ticks", result.steps},
      {"time_steps", time_steps(sim, result)},
      {"simulated_time", result.simulated_time},
      {"wall_time", result.wall_seconds},
      {"profile", profile},
      {"particles", particle_counts(sim)},
      {"stability",
       {{"nan", d.nan_count},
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
        {"events", events},
        {"warnings", warnings},
        {"notes", notes}}},
      {"metrics", sim.metrics()},
      {"gas", gas},
      {"line", line_figures(sim)},
      {"coupling", coupling},
      {"timestep", ts.verdict.empty() ? nlohmann::json()
                                      : json{{"verdict", ts.verdict},
                                             {"fraction_C", ts.fraction},
                                             {"impact_speed", ts.impact_speed},
                                             {"impact_speed_from", ts.impact_source},
                                             {"predicted_overlap_ratio", ts.overlap_ratio},
                                             {"steps_per_collision", ts.steps_per_collision},
                                             {"recommended_dt", ts.recommended_dt}}}};
}

} // namespace

nlohmann::json make_summary(const Simulation& sim, const RunResult& result,
                            const RunOptions& options) {
  return summary_fields(sim, result, options);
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
