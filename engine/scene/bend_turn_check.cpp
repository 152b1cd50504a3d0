// SPDX-License-Identifier: MIT
#include "engine/scene/bend_turn_check.hpp"
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace elbow {

namespace {
std::string vec_text(const Vec3& v) {
  auto c = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; }; // no "-0", no 1e-17 noise
  return fmt::format("[{:.6g}, {:.6g}, {:.6g}]", c(v.x()), c(v.y()), c(v.z()));
}

} // namespace

// The nearest perpendicular to what was typed is its projection onto the plane normal to
// the axis.
void check_bend_turns(const Params& p, const std::vector<PipeSegmentSpec>& pieces) {
  const Vec3 inlet_axis = p.vec3("geometry.inlet_axis");
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (pieces[k].kind != PipeSegmentSpec::Kind::bend) continue;
    Vec3 axis = inlet_axis.normalized();
    if (k > 0) {
      try {
        const std::vector<PipeSegmentSpec> before(pieces.begin(),
                                                  pieces.begin() + std::ptrdiff_t(k));
        axis = build_pipe(p.real("geometry.diameter"), p.vec3("geometry.inlet_point"), inlet_axis,
                          before, 0)
                   .outlet_axis;
      } catch (const std::invalid_argument&) {
        return; // an earlier piece is wrong: build_pipe reports it
      }
    }
    const Vec3 turn = pieces[k].turn;
    const double cosine = turn.normalized().dot(axis);
    if (std::abs(cosine) <= kPerpendicularTolerance) continue;
    const std::string key = Params::element("geometry.segment", k, "turn");
    const Vec3 nearest = turn - turn.dot(axis) * axis;
    if (nearest.norm() <= 1e-9 * turn.norm()) {
      int least = 0; // the coordinate axis least aligned with the pipe axis, made perpendicular
      for (int c = 1; c < 3; ++c)
        if (std::abs(axis[c]) < std::abs(axis[least])) least = c;
      Vec3 any = Vec3::Zero();
      any[least] = 1.0;
      any = (any - axis[least] * axis).normalized();
      p.fail(key, fmt::format("{} is parallel to the axis {} arriving at the bend; a turn must be "
                              "perpendicular to it, e.g. {}",
                              vec_text(turn), vec_text(axis), vec_text(any)));
    }
    p.fail(key, fmt::format("{} is not perpendicular to the axis {} arriving at the bend (cosine "
                            "{:.3g}); the nearest perpendicular turn is {}",
                            vec_text(turn), vec_text(axis), cosine, vec_text(nearest)));
  }
}

} // namespace elbow
