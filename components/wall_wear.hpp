// SPDX-License-Identifier: MIT
// Wall wear (docs/outputs.md, "Wall wear"): the particles' impacts on the pipe wall, per wall
// cell (components/pipe_wall_cells.hpp), and the wall volume two erosion models remove.
#pragma once
#include "components/fields.hpp"
#include <cstdint>
#include <vector>

namespace elbow {

// The erosion models' constants (scene keys wear.*; systems/erosion.hpp gives the models).
struct WearSettings {
  bool enabled = false;          // a pipe and particles
  double start = 0;              // s: impacts from this time on are counted
  double flow_stress = 2.4e9;    // Pa: Finnie's p, the wall's plastic flow stress
  double vickers_hardness = 1.0; // GPa: Oka's Hv of the wall
  double oka_wear_constant = 3;  // Oka's W, the lumped hardness factor (a Hv)^(-b)
  static constexpr std::string_view component_name = "WearSettings";
  static constexpr Persistence persistence = Persistence::scene;
};

// Accumulated over the impacts since WearSettings::start, per wall cell.
struct WallWear {
  static constexpr int angle_bins = 9; // impact angle from the wall: 0-10, ..., 80-90 degrees
  std::vector<std::uint64_t> impacts;
  std::vector<double> normal_speed_sum;     // m/s, the approach speed along the wall normal
  std::vector<double> tangential_speed_sum; // m/s, along the wall
  std::vector<std::uint64_t> angle_count;   // cell * angle_bins + bin
  std::vector<double> energy;               // J, the impacts' kinetic energy 1/2 m |v|^2
  std::vector<double> finnie_volume;        // m^3 removed, Finnie (1960)
  std::vector<double> oka_volume;           // m^3 removed, Oka et al. (2005)
  std::uint64_t total_impacts = 0;
  std::uint64_t grazing = 0;  // contacts that began without approach (sliding onto a wall)
  std::uint64_t unplaced = 0; // impacts past the open ends (no wall cell)
  void resize(std::size_t cells) {
    impacts.assign(cells, 0);
    normal_speed_sum.assign(cells, 0.0);
    tangential_speed_sum.assign(cells, 0.0);
    angle_count.assign(cells * angle_bins, 0);
    energy.assign(cells, 0.0);
    finnie_volume.assign(cells, 0.0);
    oka_volume.assign(cells, 0.0);
  }
  static constexpr std::string_view component_name = "WallWear";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("impacts", &WallWear::impacts),
                      field("normal_speed_sum", &WallWear::normal_speed_sum),
                      field("tangential_speed_sum", &WallWear::tangential_speed_sum),
                      field("angle_count", &WallWear::angle_count),
                      field("energy", &WallWear::energy),
                      field("finnie_volume", &WallWear::finnie_volume),
                      field("oka_volume", &WallWear::oka_volume),
                      field("total_impacts", &WallWear::total_impacts),
                      field("grazing", &WallWear::grazing),
                      field("unplaced", &WallWear::unplaced)};
  }
};

} // namespace elbow
