// SPDX-License-Identifier: MIT
#include "engine/io/pressure_output.hpp"
#include "engine/core/input_error.hpp"
#include "engine/io/probe_output.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

namespace elbow {

PressureProfile pressure_along_pipe(const FluidGrid& grid, const PipeSystem& pipe,
                                    const GasPressure& pressure) {
  PressureProfile out;
  if (grid.n_fluid == 0 || !(pipe.total_length > 0) || pressure.p.size() < grid.n_fluid) return out;
  // bins of at least D/5: finer ones see the cut cells through a bend as noise
  const double length = std::max(grid.h, 0.4 * pipe.radius);
  const std::size_t bins =
      std::max<std::size_t>(1, std::size_t(std::ceil(pipe.total_length / length)));
  const double width = pipe.total_length / double(bins);
  std::vector<double> sum(bins, 0.0), weight(bins, 0.0);
  for (std::size_t c = 0; c < grid.n_fluid; ++c) { // cell order: deterministic sums
    const double s = pipe_wall_query(pipe, cell_centre(grid, c)).arc_length;
    if (s < 0.0 || s > pipe.total_length) continue;
    const std::size_t b = std::min(bins - 1, std::size_t(s / width));
    sum[b] += grid.volume_fraction[c] * pressure.p[c];
    weight[b] += grid.volume_fraction[c];
  }
  for (std::size_t b = 0; b < bins; ++b)
    if (weight[b] > 0) {
      out.s.push_back((double(b) + 0.5) * width);
      out.pressure.push_back(sum[b] / weight[b]);
    }
  return out;
}

namespace {

// The text into DIR/NAME through NAME.part (nothing half-written on failure).
void write_atomically(const std::string& path, const std::string& text) {
  std::ofstream f(path + ".part");
  f << text;
  f.close();
  if (!f) {
    std::remove((path + ".part").c_str());
    throw InputError(fmt::format("{}: cannot write (disk full?)", path));
  }
  if (std::rename((path + ".part").c_str(), path.c_str()) != 0)
    throw InputError(fmt::format("{}: cannot rename the finished file into place", path));
}

std::string number_or_blank(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? fmt::format("{:.6g}", j[key].get<double>() + 0.0)
                                               : ""; // + 0.0: no "-0"
}

} // namespace

void write_pressure_outputs(const PressureProfile& profile, const nlohmann::json& breakdown,
                            const std::string& dir, const std::string& title, bool plot,
                            std::vector<std::string>& files) {
  if (profile.s.empty()) return;
  std::string text = "s_m,pressure_Pa\n";
  for (std::size_t k = 0; k < profile.s.size(); ++k)
    text += fmt::format("{:.6g},{:.6g}\n", profile.s[k], profile.pressure[k]);
  write_atomically(dir + "/pressure_along_pipe.csv", text);
  files.push_back(dir + "/pressure_along_pipe.csv");
  if (breakdown.is_object() && breakdown.contains("pieces")) {
    std::string rows = "piece";
    for (const char* c : pressure_breakdown_columns)
      rows += fmt::format(",{}", c);
    rows += "\n";
    for (const auto& p : breakdown["pieces"]) {
      rows += p.value("piece", "");
      for (const char* c : pressure_breakdown_columns) {
        rows += ',';
        rows += number_or_blank(p, c);
      }
      rows += "\n";
    }
    write_atomically(dir + "/pressure_sections.csv", rows);
    files.push_back(dir + "/pressure_sections.csv");
  }
  const std::string png = dir + "/pressure_along_pipe.png";
  std::filesystem::remove(png); // never an earlier run's plot
  if (plot) run_plot_script("scripts/plot_pressure.py", "pressure plot", dir, title);
  if (std::filesystem::exists(png)) files.push_back(png);
}

} // namespace elbow
