// SPDX-License-Identifier: MIT
#include "engine/run/run_warnings.hpp"
#include "engine/scene/particle_fit.hpp"
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace elbow {

namespace {

// Short by more than 1 % (and by more than the one particle still owed): say so.
void add_inlet_warning(const World& w, std::vector<std::string>& warnings) {
  const auto& inlet = w.get<Inlet>();
  const auto& counts = w.get<ParticleCounts>();
  if (!inlet.enabled || !w.get<Walls>().pipe || !(counts.insertion_time > 0)) return;
  const double r = w.get<Walls>().pipe->radius, area = std::numbers::pi * r * r;
  const double requested = inlet.mass_flux * area * counts.insertion_time;
  const double particle = // the largest particle: what a class may still be owed
      inlet.density * std::numbers::pi / 6.0 * std::pow(largest_diameter(inlet.sizes), 3);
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

void add_contact_warnings(const World& w, std::vector<std::string>& warnings) {
  const auto& d = w.get<Diagnostics>();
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
}

} // namespace

RunNotes dem_run_notes(const World& world, const TimestepReport& ts, const GasCflReport& gas_cfl) {
  RunNotes said;
  add_inlet_warning(world, said.warnings);
  add_contact_warnings(world, said.warnings);
  if (!ts.verdict.empty() && ts.verdict != "ok")
    said.warnings.push_back(ts.dt_limited
                                ? fmt::format("elbow check: {}: {}; use dem.dt <= {:.3g} s",
                                              ts.verdict, ts.reason, ts.recommended_dt)
                                : fmt::format("elbow check: {}: {}", ts.verdict, ts.reason));
  if (!ts.note.empty()) said.notes.push_back(ts.note);
  if (!gas_cfl.note.empty()) said.notes.push_back(gas_cfl.note);
  return said;
}

void add_gas_warnings(const GasMonitor& m, std::vector<std::string>& warnings) {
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

} // namespace elbow
