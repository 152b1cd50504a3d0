// SPDX-License-Identifier: MIT
// Analytic pipe system: straight legs (cylinders) and bends (torus sections) joined
// end to end along a centreline. This one description serves DEM walls, gas cells,
// particle insertion and probes. No triangulation: every query is exact.
#pragma once
#include "components/vec3.hpp"
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace elbow {

// Largest |cos| between a bend's turn and the axis it turns that counts as perpendicular
// (build_pipe removes such a small parallel part; a larger one is an error).
inline constexpr double kPerpendicularTolerance = 1e-9;

// One piece of the centreline, as the scene describes it.
struct PipeSegmentSpec {
  enum class Kind { straight, bend };
  Kind kind = Kind::straight;
  double length = 0;      // straight: leg length along the axis, m
  double bend_radius = 0; // bend: centreline radius R, m
  double angle = 0;       // bend: turning angle, rad (0, pi]
  Vec3 turn{0, 0, 0};     // bend: direction the axis turns towards (perpendicular to it)
};

// One resolved piece, with its frame. Arc length s runs along the centreline from the
// inlet (s = 0) to the outlet (s = total_length).
struct PipeSegment {
  PipeSegmentSpec::Kind kind = PipeSegmentSpec::Kind::straight;
  double s_begin = 0, s_end = 0;
  Vec3 start{0, 0, 0};    // centreline point at s_begin
  Vec3 axis_in{1, 0, 0};  // unit tangent at s_begin
  Vec3 axis_out{1, 0, 0}; // unit tangent at s_end
  // bend only:
  Vec3 bend_centre{0, 0, 0}; // centre of the torus
  Vec3 bend_normal{0, 0, 1}; // unit normal of the bend plane (axis_in x turn)
  double bend_radius = 0;
  double angle = 0;
  // Derived data filled by build_pipe (extensions of the original declaration):
  double length = 0;        // straight: leg length (s_end - s_begin as given), m
  Vec3 end{0, 0, 0};        // centreline point at s_end
  Vec3 radial_in{0, 0, 0};  // bend: unit vector bend_centre -> start
  Vec3 radial_out{0, 0, 0}; // bend: unit vector bend_centre -> end
};

struct Aabb {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
};

// A point on the centreline with its local frame.
struct CentrelineFrame {
  Vec3 point;
  Vec3 tangent; // unit, downstream
};

// The result of a wall query for a point p.
struct PipeWallPoint {
  double signed_distance = 0; // |p - closest| with sign: < 0 inside the pipe, > 0 outside
  Vec3 normal{0, 0, 0};       // unit wall normal at `closest`, pointing into the pipe
  Vec3 closest{0, 0, 0};      // closest point on the wall surface
  int segment = -1;           // index of the piece that owns `closest`
  double arc_length = 0;      // s of the centreline point nearest to p
};

struct PipeSystem {
  double radius = 0;          // pipe radius D/2, m
  std::uint16_t material = 0; // wall material
  std::vector<PipeSegment> segments;
  double total_length = 0;
  Vec3 inlet_point{0, 0, 0}, inlet_axis{1, 0, 0};   // inlet face centre, inward axis
  Vec3 outlet_point{0, 0, 0}, outlet_axis{1, 0, 0}; // outlet face centre, outward axis
};

// A pipe description that cannot be built: the scene key at fault (e.g.
// "geometry.segment[2].bend_radius") and what is wrong with it; what() is "key: detail".
struct PipeSpecError : std::invalid_argument {
  std::string key, detail;
  // A bend's turn not perpendicular to the axis arriving at it: the turn as given, that
  // unit axis and their cosine (the scene builder names the nearest perpendicular turn).
  bool turn_not_perpendicular = false;
  Vec3 turn = Vec3::Zero(), axis = Vec3::Zero();
  double cosine = 0;
  PipeSpecError(std::string k, std::string d)
      : std::invalid_argument(k + ": " + d), key(std::move(k)), detail(std::move(d)) {}
};

// Builds the resolved pipe from the inlet face centre, inlet axis and the piece list.
// Throws PipeSpecError naming the offending key, e.g. "geometry.segment[2].bend_radius:
// bend radius 0.02 m must exceed pipe radius 0.025 m" (0-based index).
// Rules: diameter > 0; a leg's length > 0; a bend's R > D/2, angle in (0, pi], turn non-zero
// and perpendicular to the current axis (repaired if |cos| <= 1e-9, else an error). The inlet
// axis is normalised. Self-intersection of the route is not checked (see docs/geometry.md).
PipeSystem build_pipe(double diameter, const Vec3& inlet_point, const Vec3& inlet_axis,
                      const std::vector<PipeSegmentSpec>& pieces, std::uint16_t material);

// The paper's layout (and that of the tests and benches): a straight leg of `inlet_leg`
// from the origin along `inlet_axis`, a 90 degree bend of centreline radius `bend_radius`
// turning towards `turn`, and a straight leg of `outlet_leg`.
PipeSystem build_single_bend_pipe(double diameter, double inlet_leg, double bend_radius,
                                  double outlet_leg, const Vec3& inlet_axis = Vec3(1, 0, 0),
                                  const Vec3& turn = Vec3(0, 0, 1), std::uint16_t material = 0);

// Exact closest point on the pipe wall (the union of all pieces' lateral surfaces; the
// open inlet and outlet faces are not walls). At seams the nearest piece wins, so a
// particle gets exactly one wall contact from the pipe; exact ties go to the lower index.
// The first and last legs continue beyond the open faces (a point past the outlet still
// sees the outlet leg's cylinder; an end bend gets a straight continuation owned by it), and
// arc_length continues with them (< 0 before the inlet, > total_length past the outlet).
// p = closest - signed_distance * normal. On a centreline the normal is a fixed choice.
PipeWallPoint pipe_wall_query(const PipeSystem& pipe, const Vec3& p);

// The same answer without the arc length (left 0; in a bend it costs an atan2), and the wall
// point and normal only worked out when the wall is within `reach` of p (|signed_distance| <=
// reach; returns true). Otherwise returns false with only signed_distance and segment set
// (the cheap part of the query). For contact detection with reach = the particle radius,
// and the coupling's wall layer.
bool pipe_wall_query_within(const PipeSystem& pipe, const Vec3& p, double reach,
                            PipeWallPoint& out);

// Signed distance only (< 0 inside), for gas-cell classification and sampling. Bitwise the
// signed_distance of pipe_wall_query.
double pipe_signed_distance(const PipeSystem& pipe, const Vec3& p);

// The piece that holds arc length s: the first whose s_end lies beyond it, the last past the
// outlet (the sections of the loss breakdown, the wall cells, the conveying record).
std::size_t segment_at(const PipeSystem& pipe, double s);

// A piece's name in the outputs: "inlet leg", "bend 1", "leg 3" (by its index), "outlet leg".
std::string piece_name(const PipeSystem& pipe, std::size_t k);

// Centreline point and tangent at arc length s (clamped to [0, total_length]).
CentrelineFrame centreline_at(const PipeSystem& pipe, double s);

// Bounding box of the pipe volume from the inlet face to the outlet face (exact: no padding,
// not including the extensions beyond the open faces).
Aabb pipe_bounds(const PipeSystem& pipe);

} // namespace elbow
