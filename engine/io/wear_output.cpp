// SPDX-License-Identifier: MIT
#include "engine/io/wear_output.hpp"
#include "engine/io/probe_output.hpp"
#include <cmath>
#include <numbers>

namespace elbow {
namespace {

constexpr double kSecondsPerYear = 365.25 * 24 * 3600;
constexpr double kDegrees = 180.0 / std::numbers::pi;

double mean_angle_deg(const WallWear& wear, std::size_t c) {
  double sum = 0, n = 0;
  for (int b = 0; b < WallWear::angle_bins; ++b) {
    const double k = double(wear.angle_count[c * WallWear::angle_bins + std::size_t(b)]);
    sum += k * (b + 0.5) * 90.0 / WallWear::angle_bins;
    n += k;
  }
  return n > 0 ? sum / n : 0.0;
}

} // namespace

std::vector<SurfaceCellField> wear_cell_fields(const PipeSystem& pipe, const PipeWallCells& cells,
                                               const WallWear& wear, double window) {
  const std::size_t n = cells.cells();
  const double per_s = window > 0 ? 1.0 / window : 0.0;
  std::vector<SurfaceCellField> out = {{"impacts", {}, 1},
                                       {"impact_rate", {}, 1},
                                       {"mean_normal_speed", {}, 1},
                                       {"mean_tangential_speed", {}, 1},
                                       {"mean_impact_angle", {}, 1},
                                       {"impact_energy_flux", {}, 1},
                                       {"finnie_depth_rate", {}, 1},
                                       {"oka_depth_rate", {}, 1},
                                       {"s", {}, 1},
                                       {"around_from_outer_wall", {}, 1},
                                       {"area", {}, 1},
                                       {"angle_histogram", {}, std::size_t(WallWear::angle_bins)}};
  for (auto& f : out)
    f.values.reserve(n * f.width);
  for (std::size_t c = 0; c < n; ++c) {
    const double k = double(wear.impacts[c]), a = cells.area[c];
    out[0].values.push_back(k);
    out[1].values.push_back(k * per_s / a);
    out[2].values.push_back(k > 0 ? wear.normal_speed_sum[c] / k : 0.0);
    out[3].values.push_back(k > 0 ? wear.tangential_speed_sum[c] / k : 0.0);
    out[4].values.push_back(mean_angle_deg(wear, c));
    out[5].values.push_back(wear.energy[c] * per_s / a);
    out[6].values.push_back(wear.finnie_volume[c] * per_s / a);
    out[7].values.push_back(wear.oka_volume[c] * per_s / a);
    const WallCellPlace place = wall_cell_place(pipe, cells, c);
    out[8].values.push_back(place.s);
    out[9].values.push_back(place.around_deg);
    out[10].values.push_back(a);
    for (int b = 0; b < WallWear::angle_bins; ++b)
      out[11].values.push_back(double(wear.angle_count[c * WallWear::angle_bins + std::size_t(b)]));
  }
  return out;
}

SurfaceAttributes wear_cell_attributes(const PipeSystem& pipe, const PipeWallCells& cells,
                                       double start, double end) {
  std::vector<double> bends;
  for (const PipeSegment& g : pipe.segments)
    if (g.kind == PipeSegmentSpec::Kind::bend) bends.insert(bends.end(), {g.s_begin, g.s_end});
  SurfaceAttributes a = {{"diameter", {2.0 * pipe.radius}},
                         {"window", {start, end}},
                         {"around", {double(cells.around)}},
                         {"rings", cells.ring_s}};
  if (!bends.empty()) a.push_back({"bends", bends});
  return a;
}

bool plot_wear(const std::string& dir, const std::string& title) {
  return run_plot_script("scripts/plot_wear.py", "wear map", dir, title);
}

WallCellPlace wall_cell_place(const PipeSystem& pipe, const PipeWallCells& cells,
                              std::size_t cell) {
  const std::size_t band = cell / std::size_t(cells.around);
  const int j = int(cell % std::size_t(cells.around));
  WallCellPlace p;
  p.segment = cells.ring_segment[band];
  const PipeSegment& g = pipe.segments[std::size_t(p.segment)];
  p.bend = g.kind == PipeSegmentSpec::Kind::bend;
  p.s = 0.5 * (cells.ring_s[band] + cells.ring_s[band + 1]);
  p.along = p.bend ? (p.s - g.s_begin) / g.bend_radius * kDegrees : p.s - g.s_begin;
  const double theta = (j + 0.5) * 360.0 / cells.around;
  const double outer = outer_wall_angle(pipe, cells, band) * kDegrees;
  double from_outer = theta - outer;
  while (from_outer > 180.0)
    from_outer -= 360.0;
  while (from_outer <= -180.0)
    from_outer += 360.0;
  p.around_deg = std::abs(from_outer) < 1e-9 ? 0.0 : from_outer; // no "-0" on the outer wall
  return p;
}

nlohmann::json wear_json(const PipeSystem& pipe, const PipeWallCells& cells, const WallWear& wear,
                         const WearSettings& settings, double end_time) {
  using nlohmann::json;
  const double window = std::max(0.0, end_time - settings.start);
  json j{{"window_s", json::array({settings.start, end_time})},
         {"impacts", wear.total_impacts},
         {"grazing_contacts", wear.grazing},
         {"impacts_past_open_ends", wear.unplaced},
         {"cells", cells.cells()},
         {"diameter_m", 2.0 * pipe.radius},
         {"constants",
          {{"finnie_flow_stress_Pa", settings.flow_stress},
           {"oka_vickers_hardness_GPa", settings.vickers_hardness},
           {"oka_wear_constant", settings.oka_wear_constant}}}};
  // Where a cell is, as the summary names it (its piece, how far along, round the pipe), with
  // the depth rate of `rate` (m per s of the window).
  const auto place_json = [&](std::size_t cell, double rate) {
    const WallCellPlace p = wall_cell_place(pipe, cells, cell);
    int number = 0; // the piece's number among the bends, or among the legs, from 1
    for (int i = 0; i <= p.segment; ++i)
      number += (pipe.segments[std::size_t(i)].kind == PipeSegmentSpec::Kind::bend) == p.bend;
    json place{
        {"cell", cell},
        {"name", piece_name(pipe, std::size_t(p.segment))},
        {"segment", p.segment},
        {"piece", p.bend ? "bend" : "leg"},
        {"piece_number", number},
        {"s_m", p.s},
        {"around_from_outer_wall_deg", std::isfinite(p.around_deg) ? json(p.around_deg) : json()}};
    place[p.bend ? "along_bend_deg" : "along_leg_m"] = p.along;
    place["depth_rate_m_s"] = rate;
    place["depth_rate_mm_per_year"] = rate * 1e3 * kSecondsPerYear;
    return place;
  };
  const std::pair<const char*, const std::vector<double>*> models[] = {
      {"finnie", &wear.finnie_volume}, {"oka", &wear.oka_volume}};
  // each cell's piece, for the bends' own hotspots
  std::vector<int> segment(cells.cells());
  for (std::size_t c = 0; c < cells.cells(); ++c)
    segment[c] = wall_cell_place(pipe, cells, c).segment;
  json bends = json::array();
  for (std::size_t k = 0; k < pipe.segments.size(); ++k) {
    const PipeSegment& g = pipe.segments[k];
    if (g.kind != PipeSegmentSpec::Kind::bend) continue;
    json bend{{"number", bends.size() + 1},
              {"s_begin_m", g.s_begin},
              {"s_end_m", g.s_end},
              {"angle_deg", g.angle * kDegrees}};
    for (const auto& [name, volume] : models) { // the bend's own hottest cell and its share
      double best = -1, on_bend = 0, total = 0;
      std::size_t hot = 0;
      for (std::size_t c = 0; c < cells.cells(); ++c) {
        total += (*volume)[c];
        if (segment[c] != int(k)) continue;
        on_bend += (*volume)[c];
        const double rate = (*volume)[c] / cells.area[c];
        if (rate > best) best = rate, hot = c;
      }
      bend[std::string(name) + "_hotspot"] =
          best > 0 && window > 0 ? place_json(hot, best / window) : json();
      bend[std::string(name) + "_volume_share"] = total > 0 ? json(on_bend / total) : json();
    }
    bends.push_back(bend);
  }
  j["bends"] = bends;
  for (const auto& [name, volume] : models) {
    double total = 0, best = -1;
    std::size_t hot = 0;
    for (std::size_t c = 0; c < cells.cells(); ++c) {
      total += (*volume)[c];
      const double rate = (*volume)[c] / cells.area[c];
      if (rate > best) best = rate, hot = c;
    }
    json m{{"removed_volume_rate_m3_s", window > 0 ? total / window : 0.0}};
    m["hotspot"] = best > 0 && window > 0 ? place_json(hot, best / window) : json();
    j[name] = m;
  }
  return j;
}

} // namespace elbow
