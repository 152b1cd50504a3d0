// SPDX-License-Identifier: MIT
#include "engine/scene/bend_turn_check.hpp"
#include <cmath>
#include <fmt/format.h>

namespace elbow {

namespace {
std::string vec_text(const Vec3& v) {
  auto c = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; }; // no "-0", no 1e-17 noise
  return fmt::format("[{:.6g}, {:.6g}, {:.6g}]", c(v.x()), c(v.y()), c(v.z()));
}

} // namespace

// The nearest perpendicular to what was typed is its projection onto the plane normal to
// the axis.
std::string bend_turn_message(const Vec3& turn, const Vec3& axis, double cosine) {
  const Vec3 nearest = turn - turn.dot(axis) * axis;
  if (nearest.norm() <= 1e-9 * turn.norm()) {
    int least = 0; // the coordinate axis least aligned with the pipe axis, made perpendicular
    for (int c = 1; c < 3; ++c)
      if (std::abs(axis[c]) < std::abs(axis[least])) least = c;
    Vec3 any = Vec3::Zero();
    any[least] = 1.0;
    any = (any - axis[least] * axis).normalized();
    return fmt::format("{} is parallel to the axis {} arriving at the bend; a turn must be "
                       "perpendicular to it, e.g. {}",
                       vec_text(turn), vec_text(axis), vec_text(any));
  }
  return fmt::format("{} is not perpendicular to the axis {} arriving at the bend (cosine "
                     "{:.3g}); the nearest perpendicular turn is {}",
                     vec_text(turn), vec_text(axis), cosine, vec_text(nearest));
}

} // namespace elbow
