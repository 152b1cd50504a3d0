// SPDX-License-Identifier: MIT
#include "components/pipe_wall_cells.hpp"
#include <algorithm>
#include <cmath>
#include <numbers>

namespace elbow {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A deterministic unit vector perpendicular to the unit vector t (the frame's seed at the
// inlet): the coordinate axis least aligned with t, made perpendicular.
Vec3 seed_perpendicular(const Vec3& t) {
  int least = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(t[c]) < std::abs(t[least])) least = c;
  Vec3 u = Vec3::Zero();
  u[least] = 1.0;
  u -= t[least] * t;
  return u.normalized();
}

// On a bend the transported u keeps its components along the bend normal (a) and along the
// radial direction from the bend centre (b): u(phi) = a n + b r(phi).
struct BendSplit {
  double a, b;
};
BendSplit split_on_bend(const PipeSegment& g, const Vec3& u0) {
  return {u0.dot(g.bend_normal), u0.dot(g.radial_in)};
}

} // namespace

PipeWallCells pipe_wall_cells(const PipeSystem& pipe, int around, double leg_step,
                              double bend_step) {
  PipeWallCells cells;
  cells.around = around;
  if (pipe.segments.empty()) return cells;
  const double r = pipe.radius, dtheta = kTwoPi / around;
  Vec3 u = seed_perpendicular(pipe.segments.front().axis_in);
  // Turned about the inlet axis so that the first bend's outer wall is the centre of cell 0
  // (the legs before it carry u unchanged): the cells then lie symmetric about the bend plane.
  for (const PipeSegment& g : pipe.segments)
    if (g.kind == PipeSegmentSpec::Kind::bend) {
      const BendSplit split = split_on_bend(g, u);
      const double turn = std::atan2(split.a, split.b) - 0.5 * dtheta;
      const Vec3 v = pipe.segments.front().axis_in.cross(u);
      u = (std::cos(turn) * u + std::sin(turn) * v).normalized();
      break;
    }
  cells.ring_s.push_back(0.0);
  for (std::size_t i = 0; i < pipe.segments.size(); ++i) {
    const PipeSegment& g = pipe.segments[i];
    cells.segment_u.push_back(u);
    const bool bend = g.kind == PipeSegmentSpec::Kind::bend;
    const double extent = bend ? g.angle : g.length;
    const int n = std::max(1, int(std::ceil(extent / (bend ? bend_step : leg_step))));
    const BendSplit split = bend ? split_on_bend(g, u) : BendSplit{0, 0};
    const double outer = std::atan2(split.a, split.b); // outer wall's angle in the frame
    for (int k = 1; k <= n; ++k) {
      cells.ring_s.push_back(k == n ? g.s_end : g.s_begin + (g.s_end - g.s_begin) * k / n);
      cells.ring_segment.push_back(int(i));
      const double ds = (g.s_end - g.s_begin) / n;
      for (int j = 0; j < around; ++j) {
        if (!bend) {
          cells.area.push_back(r * dtheta * ds);
          continue;
        }
        // a torus patch: r dtheta (R + r cos(theta - outer)) dphi
        const double t0 = j * dtheta - outer, t1 = (j + 1) * dtheta - outer;
        cells.area.push_back(r * (ds / g.bend_radius) *
                             (g.bend_radius * dtheta + r * (std::sin(t1) - std::sin(t0))));
      }
    }
    if (bend) u = split.a * g.bend_normal + split.b * g.radial_out;
  }
  return cells;
}

WallFrame wall_frame_at(const PipeSystem& pipe, const PipeWallCells& cells, double s) {
  s = std::clamp(s, 0.0, pipe.total_length);
  const std::size_t i = segment_at(pipe, s);
  const PipeSegment& g = pipe.segments[i];
  const Vec3& u0 = cells.segment_u[i];
  WallFrame f;
  if (g.kind == PipeSegmentSpec::Kind::straight) {
    f.point = g.start + (s - g.s_begin) * g.axis_in;
    f.tangent = g.axis_in;
    f.u = u0;
  } else {
    const double phi = std::clamp((s - g.s_begin) / g.bend_radius, 0.0, g.angle);
    const Vec3 radial = std::cos(phi) * g.radial_in + std::sin(phi) * g.axis_in;
    f.point = g.bend_centre + g.bend_radius * radial;
    f.tangent = -std::sin(phi) * g.radial_in + std::cos(phi) * g.axis_in;
    const BendSplit split = split_on_bend(g, u0);
    f.u = split.a * g.bend_normal + split.b * radial;
  }
  f.v = f.tangent.cross(f.u);
  return f;
}

Vec3 wall_point_at(const PipeSystem& pipe, const PipeWallCells& cells, double s, double theta) {
  const WallFrame f = wall_frame_at(pipe, cells, s);
  return f.point + pipe.radius * (std::cos(theta) * f.u + std::sin(theta) * f.v);
}

std::ptrdiff_t wall_cell_of(const PipeSystem& pipe, const PipeWallCells& cells,
                            const PipeWallPoint& w) {
  if (cells.bands() == 0 || !(w.arc_length >= 0.0 && w.arc_length <= pipe.total_length)) return -1;
  const auto it = std::upper_bound(cells.ring_s.begin(), cells.ring_s.end(), w.arc_length);
  const std::size_t band = std::min(
      cells.bands() - 1,
      std::size_t(std::max<std::ptrdiff_t>(0, std::ptrdiff_t(it - cells.ring_s.begin()) - 1)));
  const WallFrame f = wall_frame_at(pipe, cells, w.arc_length);
  const Vec3 d = w.closest - f.point;
  double theta = std::atan2(d.dot(f.v), d.dot(f.u));
  if (theta < 0.0) theta += kTwoPi;
  const int j = std::min(cells.around - 1, int(theta / kTwoPi * cells.around));
  return std::ptrdiff_t(band) * cells.around + j;
}

double outer_wall_angle(const PipeSystem& pipe, const PipeWallCells& cells, std::size_t band) {
  const int own = cells.ring_segment[band];
  auto is_bend = [&](int i) {
    return pipe.segments[std::size_t(i)].kind == PipeSegmentSpec::Kind::bend;
  };
  int bend = -1;
  for (int i = own; i >= 0 && bend < 0; --i)
    if (is_bend(i)) bend = i;
  for (int i = own + 1; i < int(pipe.segments.size()) && bend < 0; ++i)
    if (is_bend(i)) bend = i;
  if (bend < 0) return std::nan("");
  const PipeSegment& g = pipe.segments[std::size_t(bend)];
  const BendSplit split = split_on_bend(g, cells.segment_u[std::size_t(bend)]);
  return std::atan2(split.a, split.b);
}

} // namespace elbow
