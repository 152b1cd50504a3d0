// SPDX-License-Identifier: MIT
#include "engine/run/coupling_summary.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace elbow {
namespace {

// The distribution of NearWallSeen (docs/outputs.md, "near_wall"): share per bin, the share
// that sees less than 0.4 of the wall law (stalled), within 10 % of it, and the median.
nlohmann::json near_wall_summary(const NearWallSeen& s) {
  using nlohmann::json;
  std::uint64_t total = 0;
  for (auto c : s.ratio)
    total += c;
  json shares = json::array(), edges = json::array();
  double below = 0, within = 0, median = 0;
  std::uint64_t running = 0;
  bool median_found = false;
  for (std::size_t k = 0; k < NearWallSeen::bins; ++k) {
    const double lo = double(k) * NearWallSeen::bin_width;
    edges.push_back(lo);
    const double share = total ? double(s.ratio[k]) / double(total) : 0.0;
    shares.push_back(share);
    if (lo + NearWallSeen::bin_width <= 0.4 + 1e-12) below += share;
    if (lo >= 0.9 - 1e-9 && lo + NearWallSeen::bin_width <= 1.1 + 1e-9) within += share;
    if (!median_found && total && 2 * (running + s.ratio[k]) >= total) {
      // linear within the bin
      const double f =
          s.ratio[k] ? (0.5 * double(total) - double(running)) / double(s.ratio[k]) : 0.0;
      median = lo + f * NearWallSeen::bin_width;
      median_found = true;
    }
    running += s.ratio[k];
  }
  return json{{"evaluations", total},     {"without_reference", s.no_reference},
              {"bin_lower_edges", edges}, {"share_per_bin", shares},
              {"share_below_0_4", below}, {"share_0_9_to_1_1", within},
              {"median_ratio", median}};
}

// Exactness of the exchange: sum_c V_c S_c against the particles' deposited force, per gas
// step, relative to the largest exchange of the run; and what the gas momentum equations
// received (the face sources integrated over the active faces, per gas step) against what
// the particles felt over the interval whose reaction it was: minus their whole gas force
// (simplified: S holds drag + f_B) or minus their drag (traditional: f_B is balanced by the
// gas's own -eps_g grad p, docs/coupling.md). A sliver cell that no face reads, or a
// deposit that misses the grid, shows here.
void add_exchange_checks(const World& w, nlohmann::json& out) {
  const CouplingReport& r = w.get<CouplingReport>();
  double worst = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < r.exchange.size(); ++k) {
    worst = std::max(worst, (r.exchange[k] - r.particle_force[k]).norm());
    scale = std::max(scale, r.particle_force[k].norm());
  }
  out["exchange_mismatch_relative"] = scale > 0 ? worst / scale : 0.0;
  const bool traditional = w.get<CouplingSettings>().model == GasModel::traditional;
  const GasMonitor& gm = w.get<GasMonitor>();
  double felt_worst = 0.0;
  std::size_t paired = 0;
  for (std::size_t j = 0, k = 0; j < gm.exchange_interval_end.size(); ++j) {
    while (k < r.time.size() && r.time[k] < gm.exchange_interval_end[j])
      ++k;
    if (k == r.time.size() || r.time[k] != gm.exchange_interval_end[j]) continue;
    const Vec3 felt = traditional ? r.felt_drag[k] : r.felt_force[k];
    felt_worst = std::max(felt_worst, (gm.exchange_received[j] - felt).norm());
    ++paired;
  }
  out["received_vs_felt_relative"] = scale > 0 ? felt_worst / scale : 0.0;
  out["received_vs_felt_gas_steps"] = paired;
}

// Outlet against inlet mass flux over [begin, last] of the report's history; a warning
// when they differ by more than 5 %.
void add_mass_flux_balance(const World& w, std::size_t begin, std::size_t last,
                           nlohmann::json& steady, std::vector<std::string>& warnings) {
  const CouplingReport& r = w.get<CouplingReport>();
  const Inlet& inlet = w.get<Inlet>();
  const double duration = r.time[last] - r.time[begin];
  if (!inlet.enabled || !(duration > 0)) return;
  // the mean inserted particle's mass: at steady state each size class leaves as it came
  const ParticleCounts& counts = w.get<ParticleCounts>();
  const double mass = counts.inserted > 0 ? counts.inserted_mass / double(counts.inserted) : 0.0;
  const double area = std::numbers::pi * std::pow(w.get<Walls>().pipe->radius, 2);
  const double out_flux =
      (r.removed_outlet[last] - r.removed_outlet[begin]) * mass / (area * duration);
  const double in_flux = (r.inserted[last] - r.inserted[begin]) * mass / (area * duration);
  steady["outlet_mass_flux"] = out_flux;
  steady["inlet_mass_flux"] = in_flux;
  steady["outlet_over_inlet"] = in_flux > 0 ? out_flux / in_flux : 0.0;
  if (in_flux > 0 && std::abs(out_flux / in_flux - 1.0) > 0.05)
    warnings.push_back(fmt::format(
        "not at steady state over t = {:.3g}-{:.3g} s: the outlet mass flux {:.4g} kg/(m^2 s) "
        "differs from the inlet's {:.4g} by {:+.1f} %; lengthen scene.duration or start the "
        "probes later",
        r.time[begin], r.time[last], out_flux, in_flux, 100.0 * (out_flux / in_flux - 1.0)));
}

// The steady-state window from `window_start`: particles in the pipe, momentum exchanged per
// gas step, the mass flux balance.
nlohmann::json steady_state(const World& w, double window_start,
                            std::vector<std::string>& warnings) {
  const CouplingReport& r = w.get<CouplingReport>();
  const std::size_t n = r.time.size();
  std::size_t first = 0;
  while (first < n && r.time[first] < window_start - 1e-12)
    ++first;
  nlohmann::json steady{{"window_start_s", window_start}};
  if (n < 2 || first + 1 >= n) return steady;
  const std::size_t last = n - 1;
  const std::size_t begin = first > 0 ? first - 1 : 0; // counts at the window's start
  double mean = 0, lo = 1e300, hi = 0;
  Vec3 exchange = Vec3::Zero();
  double magnitude = 0;
  for (std::size_t k = first; k <= last; ++k) {
    mean += r.particles[k];
    lo = std::min(lo, r.particles[k]);
    hi = std::max(hi, r.particles[k]);
    exchange += r.exchange[k];
    magnitude += r.exchange[k].norm();
  }
  const double m = double(last - first + 1);
  steady["window_end_s"] = r.time[last];
  steady["particles_in_pipe_mean"] = mean / m;
  steady["particles_in_pipe_min"] = lo;
  steady["particles_in_pipe_max"] = hi;
  steady["momentum_exchange_per_gas_step_N"] = {exchange.x() / m, exchange.y() / m,
                                                exchange.z() / m};
  steady["momentum_exchange_magnitude_mean_N"] = magnitude / m;
  add_mass_flux_balance(w, begin, last, steady, warnings);
  return steady;
}

} // namespace

nlohmann::json coupling_summary(const World& w, double window_start,
                                std::vector<std::string>& warnings) {
  using nlohmann::json;
  const CouplingSettings& s = w.get<CouplingSettings>();
  const CouplingReport& r = w.get<CouplingReport>();
  json out{{"model", s.model == GasModel::traditional ? "traditional" : "simplified"},
           {"drag_law", s.drag_law == DragLaw::di_felice ? "di_felice" : "schiller_naumann"},
           {"refresh_steps", s.refresh_steps},
           {"dem_substeps_per_gas_step", s.substeps},
           {"eps_floor", s.eps_floor},
           {"refreshes", r.refreshes},
           {"wall_function_evaluations", r.wall_function},
           {"near_wall_without_friction_velocity", r.no_friction_velocity},
           {"components_without_fluid_face", r.no_fluid_face},
           {"unresolved_deposits", r.unresolved},
           {"eps_clamped_cell_steps", r.eps_clamped},
           {"eps_min_unclamped", r.min_eps_g},
           {"leaving_deposits", r.leaving_deposits}};
  out["near_wall"] = near_wall_summary(r.near_wall);
  add_exchange_checks(w, out);
  out["steady_state"] = steady_state(w, window_start, warnings);
  return out;
}

} // namespace elbow
