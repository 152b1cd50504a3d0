// SPDX-License-Identifier: MIT
// Wall surfaces: flat two-sided planes and (optionally) one analytic pipe system.
#pragma once
#include "components/fields.hpp"
#include "components/pipe_geometry.hpp"
#include "components/vec3.hpp"
#include <optional>
#include <string>
#include <vector>

namespace elbow {

struct Plane {
  Vec3 point{0, 0, 0};
  Vec3 normal{0, 0, 1}; // unit
  std::uint16_t material = 0;
  std::string name;
};

struct Walls {
  std::vector<Plane> planes;
  std::optional<PipeSystem> pipe; // wall surface number planes.size() when present
  std::size_t count() const { return planes.size() + (pipe ? 1 : 0); }
  static constexpr std::string_view component_name = "Walls";
  static constexpr Persistence persistence = Persistence::scene;
};

} // namespace elbow
