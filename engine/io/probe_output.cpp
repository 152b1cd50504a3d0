// SPDX-License-Identifier: MIT
#include "engine/io/probe_output.hpp"
#include "engine/core/input_error.hpp"
#include "engine/io/data_files.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <numbers>

namespace elbow {
namespace {

// Area of the strip of a disc of radius R between the chords at xi_lo and xi_hi of the way
// across its diameter (a probe bin's share of the cross-section).
double strip_area(double R, double xi_lo, double xi_hi) {
  auto left_of = [&](double xi) { // the disc's area left of the chord at u = x / R
    const double u = std::clamp(2.0 * xi - 1.0, -1.0, 1.0);
    return R * R * (u * std::sqrt(1.0 - u * u) + std::asin(u) + 0.5 * std::numbers::pi);
  };
  return left_of(xi_hi) - left_of(xi_lo);
}

// With a size distribution: each class's share of the probe's mass and its own profile
// across the pipe (mass percent of the class per bin, its mean axial velocity), as
// probes_by_size.csv rows and the digest's "by_size".
nlohmann::json write_size_rows(const ProbeSet& probes, const Probe& p, std::ofstream& f) {
  const SizeDistribution& sizes = probes.sizes;
  const std::size_t bins = std::size_t(p.bins);
  double total = 0;
  for (double m : p.class_mass)
    total += m;
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t c = 0; c < sizes.classes(); ++c) {
    double in_class = 0;
    for (std::size_t b = 0; b < bins; ++b)
      in_class += p.class_mass[c * bins + b];
    nlohmann::json percent = nlohmann::json::array();
    std::size_t peak = 0;
    for (std::size_t b = 0; b < bins; ++b) {
      const double m = p.class_mass[c * bins + b];
      const double pct = in_class > 0 ? 100.0 * m / in_class : 0.0;
      percent.push_back(pct);
      if (m > p.class_mass[c * bins + peak]) peak = b;
      f << fmt::format("{},{:g},{},{:.6g},{:.6g},{:.6g},{},{:.4g},{:.4g},{:.6g},{}\n", p.name,
                       p.station, c, 1e3 * class_diameter(sizes, c), 1e3 * sizes.diameter_lo[c],
                       1e3 * sizes.diameter_hi[c], b, double(b) / p.bins, double(b + 1) / p.bins,
                       pct,
                       m > 0 ? fmt::format("{:.6g}", p.class_axial_mass[c * bins + b] / m) : "");
    }
    nlohmann::json entry{
        {"class", c},
        {"diameter_m", class_diameter(sizes, c)},
        {"mass_share", total > 0 ? nlohmann::json(in_class / total) : nlohmann::json()},
        {"mass_percent", percent}};
    if (in_class > 0)
      entry["peak"] = {
          {"bin", peak}, {"from", double(peak) / p.bins}, {"to", double(peak + 1) / p.bins}};
    out.push_back(entry);
  }
  return out;
}

} // namespace

nlohmann::json write_probe_csv(const ProbeSet& probes, const std::string& dir, double end_time) {
  nlohmann::json digest = nlohmann::json::array();
  if (probes.probes.empty()) return digest;
  const std::string path = dir + "/probes.csv";
  const bool by_size = probes.sizes.classes() > 1;
  const std::string size_path = dir + "/probes_by_size.csv";
  std::ofstream sizes_file;
  if (by_size) {
    sizes_file.open(size_path + ".part");
    sizes_file << "probe,station_D,size_class,diameter_mm,diameter_lo_mm,diameter_hi_mm,bin,xi_lo,"
                  "xi_hi,mass_percent_of_class,mean_axial_velocity_m_s\n";
  }
  {
    std::ofstream f(path + ".part");
    f << "probe,station_D,bin,xi_lo,xi_hi,mass_percent,mean_speed_m_s,mean_axial_velocity_m_s,"
         "crossings_total,window_start_s,window_end_s,gas_axial_velocity_m_s,"
         "solids_volume_fraction\n";
    for (const Probe& p : probes.probes) {
      double total = 0;
      for (double m : p.mass)
        total += m;
      const double window = std::min(p.t_end, end_time) - p.t_start;
      nlohmann::json percent = nlohmann::json::array(), gas = nlohmann::json::array(),
                     solids = nlohmann::json::array();
      for (int b = 0; b < p.bins; ++b) {
        const double m = p.mass[std::size_t(b)];
        const double pct = total > 0 ? 100.0 * m / total : 0.0;
        percent.push_back(pct);
        // the gas the particles see there, and the solids' volume fraction: their volume flux
        // through the bin's strip of the cross-section over their mean axial velocity
        const double ug =
            p.gas_samples > 0 ? p.gas_axial_sum[std::size_t(b)] / p.gas_samples : std::nan("");
        const double vax = m > 0 ? p.axial_mass[std::size_t(b)] / m : 0.0;
        const double area =
            strip_area(0.5 * probes.diameter, double(b) / p.bins, double(b + 1) / p.bins);
        const double fraction = m > 0 && vax > 0 && window > 0 && probes.particle_density > 0
                                    ? m / probes.particle_density / (area * window * vax)
                                    : std::nan("");
        gas.push_back(std::isfinite(ug) ? nlohmann::json(ug) : nlohmann::json());
        solids.push_back(std::isfinite(fraction) ? nlohmann::json(fraction) : nlohmann::json());
        f << fmt::format("{},{:g},{},{:.4g},{:.4g},{:.6g},{},{},{},{},{},{},{}\n", p.name,
                         p.station, b, double(b) / p.bins, double(b + 1) / p.bins, pct,
                         m > 0 ? fmt::format("{:.6g}", p.speed_mass[std::size_t(b)] / m) : "",
                         m > 0 ? fmt::format("{:.6g}", p.axial_mass[std::size_t(b)] / m) : "",
                         p.crossings, p.t_start < 1e299 ? fmt::format("{:g}", p.t_start) : "",
                         p.t_end < 1e299 ? fmt::format("{:g}", p.t_end) : "",
                         std::isfinite(ug) ? fmt::format("{:.6g}", ug) : "",
                         std::isfinite(fraction) ? fmt::format("{:.6g}", fraction) : "");
      }
      // Where the rope is: the bin with the most mass (the first of equals).
      int peak = 0;
      for (int b = 1; b < p.bins; ++b)
        if (p.mass[std::size_t(b)] > p.mass[std::size_t(peak)]) peak = b;
      const nlohmann::json window_end =
          p.t_end < 1e299 ? nlohmann::json(p.t_end) : nlohmann::json(); // null: end of the run
      nlohmann::json entry{
          {"probe", p.name},
          {"station_D", p.station},
          {"bend", p.bend},
          {"bends", p.bends},
          {"crossings", p.crossings},
          {"window",
           {p.t_start < 1e299 ? nlohmann::json(p.t_start) : nlohmann::json(), window_end}},
          {"mass_percent", percent},
          {"gas_axial_velocity_m_s", gas},
          {"solids_volume_fraction", solids}};
      if (p.auto_start) // t_start = "auto": when it opened (null: never)
        entry["window_opened_at"] =
            probes.watch.opened_at >= 0 ? nlohmann::json(probes.watch.opened_at) : nlohmann::json();
      if (total > 0)
        entry["peak"] = {{"bin", peak},
                         {"from", double(peak) / p.bins},
                         {"to", double(peak + 1) / p.bins},
                         {"mass_percent", percent[std::size_t(peak)]}};
      // Both ways through the plane: the backflow and the net flux over the window.
      entry["crossings_back"] = p.back_crossings;
      entry["mass_down_kg"] = total;
      entry["mass_back_kg"] = p.back_mass;
      entry["backflow_share"] = total > 0 ? nlohmann::json(p.back_mass / total) : nlohmann::json();
      const double area = 0.25 * std::numbers::pi * probes.diameter * probes.diameter;
      entry["net_mass_flux_kg_m2_s"] =
          window > 0 ? nlohmann::json((total - p.back_mass) / (area * window)) : nlohmann::json();
      if (by_size) entry["by_size"] = write_size_rows(probes, p, sizes_file);
      digest.push_back(entry);
      if (p.map_bins > 0) {
        const std::string map_path = dir + "/probe_map_" + p.name + ".csv";
        std::ofstream g(map_path + ".part");
        g << "# rows: inner (0) -> outer (1) wall; columns: binormal -0.5 -> 0.5 (D); mass "
             "percent\n";
        for (int r = 0; r < p.map_bins; ++r) {
          for (int c = 0; c < p.map_bins; ++c) {
            const double m = p.map_mass[std::size_t(r) * std::size_t(p.map_bins) + std::size_t(c)];
            g << (c ? "," : "") << fmt::format("{:.6g}", total > 0 ? 100.0 * m / total : 0.0);
          }
          g << "\n";
        }
        g.close();
        if (!g || std::rename((map_path + ".part").c_str(), map_path.c_str()) != 0) {
          std::remove((map_path + ".part").c_str());
          std::remove((path + ".part").c_str());
          throw InputError(fmt::format("{}: cannot write (disk full?)", map_path));
        }
      }
    }
    f.close();
    if (!f) {
      std::remove((path + ".part").c_str());
      throw InputError(fmt::format("{}: cannot write (disk full?)", path));
    }
  }
  if (by_size) {
    sizes_file.close();
    if (!sizes_file) {
      std::remove((size_path + ".part").c_str());
      std::remove((path + ".part").c_str());
      throw InputError(fmt::format("{}: cannot write (disk full?)", size_path));
    }
    if (std::rename((size_path + ".part").c_str(), size_path.c_str()) != 0)
      throw InputError(fmt::format("{}: cannot rename the finished file into place", size_path));
  }
  if (std::rename((path + ".part").c_str(), path.c_str()) != 0)
    throw InputError(fmt::format("{}: cannot rename the finished file into place", path));
  return digest;
}

std::vector<std::string> probe_window_warnings(const ProbeSet& probes, double end_time) {
  std::vector<std::string> out;
  for (const Probe& probe : probes.probes)
    if (probe.auto_start && probe.t_start >= end_time)
      out.push_back(fmt::format(
          "probe {}: its automatic window never opened: the line did not become steady (the "
          "outlet within {:g} % of the inlet and the particles in the pipe within {:g} %, over "
          "{:.3g} s) by the end of the run at {:g} s; lengthen scene.duration or set "
          "probe[].t_start",
          probe.name, 100 * probes.watch.tolerance, 100 * probes.watch.tolerance, probes.watch.span,
          end_time));
    else if (probe.t_start >= end_time)
      out.push_back(fmt::format("probe {}: its averaging window never opened (t_start = {:g} s, "
                                "the run ended at {:g} s); lower probe[].t_start or lengthen "
                                "scene.duration",
                                probe.name, probe.t_start, end_time));
  return out;
}

nlohmann::json write_probe_outputs(const ProbeSet& probes, const std::string& dir,
                                   const std::string& title, bool plot, double end_time,
                                   std::vector<std::string>& files) {
  nlohmann::json digest = write_probe_csv(probes, dir, end_time);
  if (probes.probes.empty()) return digest;
  files.push_back(dir + "/probes.csv");
  if (probes.sizes.classes() > 1) files.push_back(dir + "/probes_by_size.csv");
  std::vector<std::string> plots = {"probes_distribution.png", "probes_velocity.png"};
  if (probes.probes.size() >= 4) plots.push_back("probes_mean_velocity.png");
  if (probes.sizes.classes() > 1) plots.push_back("probes_by_size.png");
  bool any_window_open = false;
  for (const Probe& probe : probes.probes) {
    any_window_open = any_window_open || probe.t_start < end_time;
    if (probe.map_bins > 0) {
      files.push_back(dir + "/probe_map_" + probe.name + ".csv");
      plots.push_back("probe_map_" + probe.name + ".png");
    }
  }
  for (const auto& png : plots)
    std::filesystem::remove(dir + "/" + png);
  if (plot && any_window_open) plot_probes(dir, title); // no plot of windows that never opened
  for (const auto& png : plots)
    if (std::filesystem::exists(dir + "/" + png)) files.push_back(dir + "/" + png);
  return digest;
}

bool run_plot_script(const char* script, const char* what, const std::string& dir,
                     const std::string& title) {
  const auto path = data_file_or_note(script, what);
  if (!path) return false;
  const std::string cmd = fmt::format("/usr/bin/python3 '{}' '{}' '{}'", *path, dir, title);
  // The script's own messages go into the one note line (a full disk would otherwise print
  // one line per plot before the run's error).
  std::FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) {
    fmt::print(stderr, "note: {} not written (cannot start {})\n", what, cmd);
    return false;
  }
  std::string said;
  char line[512];
  while (std::fgets(line, sizeof line, pipe) != nullptr)
    said += line;
  if (::pclose(pipe) != 0) {
    std::string first = said.substr(0, said.find('\n'));
    if (first.empty()) first = cmd + " failed";
    fmt::print(stderr, "note: {} not written ({})\n", what, first);
    return false;
  }
  if (!said.empty()) fmt::print(stderr, "{}", said); // a warning of a successful run
  return true;
}

bool plot_probes(const std::string& dir, const std::string& title) {
  return run_plot_script("scripts/plot_probes.py", "probe plots", dir, title);
}

} // namespace elbow
