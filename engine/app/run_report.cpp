// SPDX-License-Identifier: MIT
#include "engine/app/run_report.hpp"
#include <fmt/format.h>

namespace elbow {

namespace {

std::string value_text(const nlohmann::json& v) {
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  if (v.is_null()) return "-";
  return v.dump();
}

// "collisions 1, max_overlap_percent_of_diameter 0.31, first_collision.restitution 0.4"
void flatten(const nlohmann::json& j, const std::string& prefix, std::string& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      flatten(*it, key, out);
    else
      out += fmt::format("  {:<40} {}\n", key, value_text(*it));
  }
}

} // namespace

std::string steps_text(const nlohmann::json& s) {
  const auto& t = s.at("time_steps");
  auto stage = [](const nlohmann::json& j, const char* what) {
    return fmt::format("{} {} steps of {:g} s", j.at("steps").get<std::uint64_t>(), what,
                       j.at("dt").get<double>());
  };
  if (t.contains("gas") && t.contains("dem"))
    return stage(t["gas"], "gas") + " (" + stage(t["dem"], "DEM") + ")";
  if (t.contains("gas")) return stage(t["gas"], "gas");
  if (t.contains("dem")) return stage(t["dem"], "DEM");
  return fmt::format("{} steps", s.at("ticks").get<std::uint64_t>());
}

std::string run_report(const nlohmann::json& s, const SceneInfo& info) {
  std::string out;
  const auto& p = s.at("particles");
  if (info.dem) {
    const char* where = p.contains("mass_flux_requested") ? "in the pipe" : "in the scene";
    out += fmt::format(
        "particles: {} inserted, {} removed ({} at the outlet, {} back out of the "
        "inlet), {} {}, {} escaped\n",
        p.at("inserted").get<std::uint64_t>(), p.at("removed").get<std::uint64_t>(),
        p.at("removed_outlet").get<std::uint64_t>(), p.at("removed_inlet").get<std::uint64_t>(),
        p.at("final").get<std::uint64_t>(), where, p.at("escaped").get<std::uint64_t>());
    if (p.contains("mass_flux_requested")) {
      const double req = p.at("mass_flux_requested").get<double>();
      const double got = p.at("mass_flux_achieved").get<double>();
      out += fmt::format("mass flux: requested {:.4g} kg/(m^2 s), achieved {:.4g} ({:+.2f} %)\n",
                         req, got, req > 0 ? 100.0 * (got - req) / req : 0.0);
    }
    if (p.contains("sizes")) { // a size distribution: each class's share asked for and inserted
      const auto& z = p["sizes"];
      std::string classes;
      for (const auto& c : z["classes"])
        classes += fmt::format(
            "{}{:.3g} mm {:.3g}/{} %", classes.empty() ? "" : ", ",
            1e3 * c["diameter_m"].get<double>(), 100.0 * c["mass_fraction"].get<double>(),
            c["mass_fraction_inserted"].is_number()
                ? fmt::format("{:.3g}", 100.0 * c["mass_fraction_inserted"].get<double>())
                : std::string("-"));
      out += fmt::format(
          "sizes: {}, {:.3g}-{:.3g} mm, d32 {:.3g} mm; per class requested/inserted "
          "mass: {}\n",
          z["distribution"].get<std::string>() == "rosin_rammler" ? "Rosin-Rammler" : "listed",
          1e3 * z["smallest_diameter_m"].get<double>(), 1e3 * z["largest_diameter_m"].get<double>(),
          1e3 * z["sauter_mean_diameter_m"].get<double>(), classes);
    }
  }
  if (s.contains("probes"))
    for (const auto& probe : s.at("probes")) {
      const auto& window = probe.at("window");
      const std::string until =
          window[1].is_null() ? "end" : fmt::format("{:g} s", window[1].get<double>());
      const int bends = probe.value("bends", 1);
      const std::string after =
          bends > 1 ? fmt::format("bend {} of {}", probe.value("bend", bends), bends) : "the bend";
      const bool automatic = probe.contains("window_opened_at");
      const std::string from = window[0].is_null()
                                   ? "auto, never opened"
                                   : fmt::format("{}{:g} s to {}", automatic ? "auto: " : "",
                                                 window[0].get<double>(), until);
      out += fmt::format("probe {} ({:g} D after {}, window {}): {} crossings",
                         probe.at("probe").get<std::string>(), probe.at("station_D").get<double>(),
                         after, from, probe.at("crossings").get<std::uint64_t>());
      if (probe.contains("peak"))
        out += fmt::format(
            ", peak {:.3g} % of the mass at {:.2g}-{:.2g} of the way from the inner to the "
            "outer wall",
            probe["peak"]["mass_percent"].get<double>(), probe["peak"]["from"].get<double>(),
            probe["peak"]["to"].get<double>());
      if (probe.contains("net_mass_flux_kg_m2_s") && probe["net_mass_flux_kg_m2_s"].is_number() &&
          probe.contains("backflow_share") && probe["backflow_share"].is_number())
        out += fmt::format("; net {:.3g} kg/(m^2 s), backflow {:.2g} % of the mass",
                           probe["net_mass_flux_kg_m2_s"].get<double>(),
                           100.0 * probe["backflow_share"].get<double>());
      if (probe.contains("by_size")) { // where each size class crosses
        std::string by;
        for (const auto& c : probe["by_size"])
          if (c.contains("peak"))
            by += fmt::format("{}{:.3g} mm at {:.2g}-{:.2g}", by.empty() ? "" : ", ",
                              1e3 * c["diameter_m"].get<double>(), c["peak"]["from"].get<double>(),
                              c["peak"]["to"].get<double>());
        if (!by.empty()) out += "; peaks by size: " + by;
      }
      out += "\n";
    }
  if (s.contains("gas") && s["gas"].is_object() && s["gas"].contains("pressure_drop_Pa"))
    out +=
        fmt::format("gas: pressure drop {:.4g} Pa over {:.3g} m of pipe (mean of the last fifth of "
                    "the run, spread {:.3g} Pa)\n",
                    s["gas"]["pressure_drop_Pa"].get<double>(),
                    s["gas"]["pressure_drop_stations_m"].get<double>(),
                    s["gas"]["pressure_drop_spread_Pa"].get<double>());
  if (s.contains("pressure_breakdown") && s["pressure_breakdown"].is_object()) {
    std::string pieces; // each piece's drop, the gas's own part beside the solids'
    for (const auto& p : s["pressure_breakdown"]["pieces"]) {
      pieces += fmt::format("{}{} {:.3g} (gas {:.3g}", pieces.empty() ? "" : ", ",
                            p["piece"].get<std::string>(), p["pressure_drop_Pa"].get<double>(),
                            p["gas_Pa"].get<double>());
      if (p["solids_Pa"].is_number())
        pieces += fmt::format(", solids {:.3g}", p["solids_Pa"].get<double>());
      pieces += fmt::format(", rest {:.3g})", p["rest_Pa"].get<double>());
    }
    out += fmt::format("pressure by piece [Pa]: {}\n", pieces);
  }
  if (s.contains("gas") && s["gas"].is_object() && s["gas"].contains("loss_breakdown")) {
    const auto& b = s["gas"]["loss_breakdown"];
    const bool solids = b.value("includes_solids", false);
    for (const auto& bend : b.value("bends", nlohmann::json::array()))
      out += fmt::format("gas: {} K = {:.3g} beyond straight-pipe friction{}, equivalent length "
                         "{:.3g} D ({:.3g} m)\n",
                         bend["name"].get<std::string>(), bend["loss_coefficient"].get<double>(),
                         solids ? " (gas and solids together)" : "",
                         bend["equivalent_length_D"].get<double>(),
                         bend["equivalent_length_m"].get<double>());
  }
  if (s.contains("line") && s["line"].is_object()) {
    const auto& l = s["line"];
    out += fmt::format("line: gas {:.4g} m/s, {:.4g} m^3/h ({:.4g} kg/h)",
                       l["gas_velocity_m_s"].get<double>(), l["gas_volume_flow_m3_h"].get<double>(),
                       l["gas_mass_flow_kg_h"].get<double>());
    if (l.contains("solids_rate_kg_h"))
      out += fmt::format(", solids {:.4g} kg/h, mass loading {:.3g}",
                         l["solids_rate_kg_h"].get<double>(), l["mass_loading"].get<double>());
    if (l["froude"].is_number()) out += fmt::format(", Froude {:.3g}", l["froude"].get<double>());
    out += "\n";
  }
  if (s.contains("conveying") && s["conveying"].is_object()) {
    const auto& c = s["conveying"];
    out += fmt::format("conveying: {}", c["flow_regime"].get<std::string>());
    if (c.contains("particles_held"))
      out += fmt::format(" (the pipe holds {:.0f} particles, {:+.3g} per s; terminal velocity "
                         "{:.3g} m/s against the gas's {:.3g})",
                         c["particles_held"]["mean"].get<double>(),
                         c["particles_held"]["growth_per_s"].get<double>(),
                         c["terminal_velocity_m_s"].get<double>(),
                         c["gas_velocity_m_s"].get<double>());
    out += "\n";
  }
  if (s.contains("wear") && s["wear"].is_object()) {
    const auto& w = s["wear"];
    out += fmt::format("wear: {} wall impacts from t = {:g} s", w["impacts"].get<std::uint64_t>(),
                       w["window_s"][0].get<double>());
    for (const char* model : {"finnie", "oka"}) {
      const auto& h = w[model]["hotspot"];
      if (!h.is_object()) continue;
      const bool bend = h["piece"] == "bend";
      out += fmt::format(
          "; {} hotspot {} at {:.3g} {} along", model == std::string("finnie") ? "Finnie" : "Oka",
          h["name"].get<std::string>(), h[bend ? "along_bend_deg" : "along_leg_m"].get<double>(),
          bend ? "deg" : "m");
      if (h["around_from_outer_wall_deg"].is_number())
        out += fmt::format(", {:.0f} deg from the outer wall",
                           h["around_from_outer_wall_deg"].get<double>());
      out += fmt::format(", {:.3g} mm/year", h["depth_rate_mm_per_year"].get<double>());
    }
    out += "\n";
    if (w["bends"].size() > 1) // several bends: each one's own hotspot (Oka: steep impacts)
      for (const auto& b : w["bends"]) {
        const auto& h = b["oka_hotspot"];
        if (!h.is_object()) continue;
        out += fmt::format("wear: bend {}: Oka hotspot at {:.3g} deg along", b["number"].get<int>(),
                           h["along_bend_deg"].get<double>());
        if (h["around_from_outer_wall_deg"].is_number())
          out += fmt::format(", {:.0f} deg from the outer wall",
                             h["around_from_outer_wall_deg"].get<double>());
        const auto share = [&](const char* key) { // null when a model removed nothing
          return b[key].is_number() ? fmt::format("{:.0f} %", 100.0 * b[key].get<double>())
                                    : std::string("none");
        };
        out += fmt::format(", {:.3g} mm/year; {} of the Oka volume removed, {} of Finnie's\n",
                           h["depth_rate_mm_per_year"].get<double>(), share("oka_volume_share"),
                           share("finnie_volume_share"));
      }
  }
  if (s.contains("metrics") && !s["metrics"].empty()) {
    out += "monitored particle:\n";
    flatten(s["metrics"], "", out);
  }
  if (s.contains("files") && !s["files"].empty()) {
    out += "files written:\n";
    for (const auto& f : s["files"])
      out += "  " + f.get<std::string>() + "\n";
  }
  return out;
}

} // namespace elbow
