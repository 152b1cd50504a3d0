// SPDX-License-Identifier: MIT
// The particles each piece of the pipe holds over a coupled run (docs/outputs.md, "Conveying
// limits"): the record the summary reads saltation, choking and blockage from.
#pragma once
#include "components/fields.hpp"
#include "components/vec3.hpp"
#include <cstddef>
#include <cstdint>
#include <vector>

namespace elbow {

struct LineHoldup {
  int every = 10;           // gas steps between samples (scene)
  std::size_t segments = 0; // pieces of the pipe (scene)
  double settled_speed = 0; // m/s: a particle in wall contact slower than this rests (scene)
  std::vector<std::int16_t> cell_piece; // the piece of each fluid cell (by arc length) (scene)
  std::vector<Vec3> cell_direction;     // of each fluid cell, downstream: its leg's axis, or in a
                                        // bend the centreline tangent at its arc length (scene)
  std::vector<double> time;             // s, per sample
  std::vector<double> held;    // per sample and piece: particles whose centre lies on the piece
  std::vector<double> settled; // of those, in contact with the wall and slower than settled_speed
  // per sample and piece: the force the particles take from the gas there, sum V_c S_c along
  // each cell's downstream direction, N (the gas loses it; over the area it is the solids'
  // pressure drop)
  std::vector<double> solids_force;
  std::vector<double> inserted, removed_outlet; // particles so far, per sample
  static constexpr std::string_view component_name = "LineHoldup";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("time", &LineHoldup::time),
                      field("held", &LineHoldup::held),
                      field("settled", &LineHoldup::settled),
                      field("solids_force", &LineHoldup::solids_force),
                      field("inserted", &LineHoldup::inserted),
                      field("removed_outlet", &LineHoldup::removed_outlet)};
  }
};

} // namespace elbow
