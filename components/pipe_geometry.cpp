// SPDX-License-Identifier: MIT
// Analytic pipe geometry: straight legs (cylinders) and bends (torus sections).
// See docs/geometry.md for the conventions (signs, seams, open ends).
#include "components/pipe_geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace elbow {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfPi = kPi / 2; // exact halving: the double nearest pi/2
constexpr double kInf = std::numeric_limits<double>::infinity();

// cos and sin, exact for the quarter and half turns (so a 90 degree bend from +x towards +z
// gives an outlet axis of exactly +z).
void cos_sin(double phi, double& c, double& s) {
  if (phi == kHalfPi) {
    c = 0.0;
    s = 1.0;
  } else if (phi == kPi) {
    c = -1.0;
    s = 0.0;
  } else {
    c = std::cos(phi);
    s = std::sin(phi);
  }
}

// A deterministic unit vector perpendicular to the unit vector a.
Vec3 any_perpendicular(const Vec3& a) {
  int k = 0;
  if (std::abs(a.y()) < std::abs(a[k])) k = 1;
  if (std::abs(a.z()) < std::abs(a[k])) k = 2;
  Vec3 v = Vec3::Zero();
  v[k] = 1.0;
  v -= a[k] * a;
  return v.normalized();
}

std::string vec_str(const Vec3& v) {
  std::ostringstream os;
  os << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return os.str();
}

[[noreturn]] void fail_piece(std::size_t i, const char* field, const std::string& what) {
  std::ostringstream os;
  os << "geometry.segment[" << i << "]";
  throw PipeSpecError(os.str() + "." + field, what);
}

// Which surface a wall answer comes from.
enum class Part : unsigned char { straight, bend, inlet_extension, outlet_extension };

// Full geometry of one piece's answer (only computed for the winner). q is p minus the
// centreline point c with the tangent component removed, so it lies in the plane of the wall
// circle at c.
struct PieceGeometry {
  Vec3 c{0, 0, 0};
  Vec3 q{0, 0, 0};
  const Vec3* tangent = nullptr; // set when q was found by projecting out this tangent
  double s = 0;                  // arc length of c (bend interior: from phi_x, phi_y)
  double phi_x = 0, phi_y = 0;   // bend interior: rho cos(phi), rho sin(phi)
  bool bend_interior = false;
};

// Cylinder about o + u a, lateral wall for u in [umin, umax] (either may be infinite); s0 is
// the arc length at o. Returns false, computing nothing more, when the wall's slab alone puts
// it at least `best` away (the piece cannot win then). Otherwise sets dist (unsigned distance
// to the wall) and qn (distance from the centreline point), and the geometry if Full.
template <bool Full>
inline bool eval_straight(const Vec3& p, const Vec3& o, const Vec3& a, double umin, double umax,
                          double s0, double r, double best, double& dist, double& qn,
                          PieceGeometry* geo) {
  const Vec3 w = p - o;
  const double u = w.dot(a);
  const double below = umin - u, above = u - umax; // > 0: beyond that end
  if (below >= best || above >= best) return false;
  const Vec3 q = w - u * a;
  qn = q.norm();
  const double e = qn - r;
  double uc = u;
  if (below > 0.0 || above > 0.0) { // the nearest wall point is on the end rim
    uc = below > 0.0 ? umin : umax;
    const double h = u - uc;
    dist = std::sqrt(h * h + e * e);
  } else {
    dist = std::abs(e);
  }
  if constexpr (Full) {
    geo->c = o + uc * a;
    geo->q = q;
    geo->tangent = &a;
    geo->s = s0 + uc;
    geo->bend_interior = false;
  }
  return true;
}

// Torus section. The squared distance from p to the wall circle at angle phi grows strictly
// with the angular distance |phi - phi_p| (phi_p: angle of p's projection on the bend plane)
// when R > r, so the nearest circle is at phi_p when that lies in [0, angle], else at the end
// angularly nearer to phi_p. The wall lies in the wedge (x - C).axis_in >= 0 and
// (x - C).axis_out <= 0 (angle <= pi), which gives the cheap lower bound.
template <bool Full>
inline bool eval_bend(const Vec3& p, const PipeSegment& g, double r, double best, double& dist,
                      double& qn, PieceGeometry* geo) {
  const Vec3 w = p - g.bend_centre;
  const double sin_from_start = w.dot(g.axis_in); // rho sin(phi_p)
  const double sin_to_end = w.dot(g.axis_out);    // rho sin(phi_p - angle)
  if (-sin_from_start >= best || sin_to_end >= best) return false;
  const double z = w.dot(g.bend_normal);
  const Vec3 d = w - z * g.bend_normal;             // projection on the bend plane, from the centre
  const double cos_from_start = d.dot(g.radial_in); // rho cos(phi_p)
  if (sin_from_start >= 0.0 && sin_to_end <= 0.0) {
    const double rho2 = d.squaredNorm();
    if (rho2 > 0.0) {
      const double rho = std::sqrt(rho2);
      const double x = rho - g.bend_radius;
      qn = std::sqrt(x * x + z * z);
      dist = std::abs(qn - r);
      if constexpr (Full) {
        const Vec3 radial = d * (1.0 / rho);
        geo->c = g.bend_centre + g.bend_radius * radial;
        geo->q = x * radial + z * g.bend_normal; // exactly in the circle's plane
        geo->tangent = nullptr;
        geo->phi_x = cos_from_start;
        geo->phi_y = sin_from_start;
        geo->bend_interior = true;
      }
      return true;
    }
    // p on the bend axis: every wall circle is equally near; take the start (below).
  }
  const bool at_end = d.dot(g.radial_out) > cos_from_start; // ties go to the start
  const Vec3& c = at_end ? g.end : g.start;
  const Vec3& t = at_end ? g.axis_out : g.axis_in;
  const Vec3 w2 = p - c;
  const double h = w2.dot(t);
  const Vec3 q = w2 - h * t;
  qn = q.norm();
  const double e = qn - r;
  dist = std::sqrt(h * h + e * e);
  if constexpr (Full) {
    geo->c = c;
    geo->q = q;
    geo->tangent = &t;
    geo->s = at_end ? g.s_end : g.s_begin;
    geo->bend_interior = false;
  }
  return true;
}

// Evaluates one surface of the pipe (piece i, or an end bend's extension leg).
template <bool Full>
inline bool eval_part(const PipeSystem& pipe, int i, Part part, const Vec3& p, double best,
                      double& dist, double& qn, PieceGeometry* geo) {
  const PipeSegment& g = pipe.segments[static_cast<std::size_t>(i)];
  const int last = static_cast<int>(pipe.segments.size()) - 1;
  switch (part) {
  case Part::straight:
    return eval_straight<Full>(p, g.start, g.axis_in, i == 0 ? -kInf : 0.0,
                               i == last ? kInf : g.length, g.s_begin, pipe.radius, best, dist, qn,
                               geo);
  case Part::bend:
    return eval_bend<Full>(p, g, pipe.radius, best, dist, qn, geo);
  case Part::inlet_extension:
    return eval_straight<Full>(p, g.start, g.axis_in, -kInf, 0.0, g.s_begin, pipe.radius, best,
                               dist, qn, geo);
  case Part::outlet_extension:
    return eval_straight<Full>(p, g.end, g.axis_out, 0.0, kInf, g.s_end, pipe.radius, best, dist,
                               qn, geo);
  }
  return false;
}

struct Nearest {
  double dist = kInf;
  double qn = 0;
  int seg = -1;
  Part part = Part::straight;
};

// Nearest surface over the whole pipe. Surfaces are scanned in pipe order and only a strictly
// nearer one replaces the best, so ties go to the lower index (for an end bend, its extension
// leg comes first at the inlet and last at the outlet). A surface skipped by its lower bound
// is at least as far as the best so far, so skipping never changes the answer.
inline Nearest nearest_surface(const PipeSystem& pipe, const Vec3& p) {
  Nearest best;
  const int n = static_cast<int>(pipe.segments.size());
  if (n == 0) return best;
  double dist = 0, qn = 0;
  auto consider = [&](int i, Part part) {
    if (eval_part<false>(pipe, i, part, p, best.dist, dist, qn, nullptr) && dist < best.dist) {
      best.dist = dist;
      best.qn = qn;
      best.seg = i;
      best.part = part;
    }
  };
  if (pipe.segments.front().kind == PipeSegmentSpec::Kind::bend) consider(0, Part::inlet_extension);
  for (int i = 0; i < n; ++i)
    consider(i, pipe.segments[static_cast<std::size_t>(i)].kind == PipeSegmentSpec::Kind::bend
                    ? Part::bend
                    : Part::straight);
  if (pipe.segments.back().kind == PipeSegmentSpec::Kind::bend)
    consider(n - 1, Part::outlet_extension);
  return best;
}

// Exact axis-aligned extent of a torus section's volume along coordinate k.
void bend_extent(const PipeSegment& g, double r, int k, double& lo, double& hi) {
  // Radial unit vector e(phi) = cos(phi) e0 + sin(phi) e1; its k-th component is
  // A cos(phi) + B sin(phi) = M cos(phi - phi0).
  const double A = g.radial_in[k], B = g.axis_in[k];
  double e_max = std::max(A, g.radial_out[k]);
  double e_min = std::min(A, g.radial_out[k]);
  const double M = std::hypot(A, B);
  if (M > 0.0) {
    double phi0 = std::atan2(B, A); // where the component peaks
    if (phi0 < 0.0) phi0 += 2.0 * kPi;
    if (phi0 <= g.angle) e_max = M;
    double phi1 = phi0 + kPi; // where it bottoms out
    if (phi1 >= 2.0 * kPi) phi1 -= 2.0 * kPi;
    if (phi1 <= g.angle) e_min = -M;
  }
  // The wall circle at phi reaches centre_k + R e_k + r sqrt(e_k^2 + n_k^2) at most, and
  // that increases with e_k when R > r; the minimum mirrors it.
  const double nk2 = g.bend_normal[k] * g.bend_normal[k];
  const double c = g.bend_centre[k], R = g.bend_radius;
  hi = c + R * e_max + r * std::sqrt(std::min(1.0, e_max * e_max + nk2));
  lo = c + R * e_min - r * std::sqrt(std::min(1.0, e_min * e_min + nk2));
}

} // namespace

PipeSystem build_pipe(double diameter, const Vec3& inlet_point, const Vec3& inlet_axis,
                      const std::vector<PipeSegmentSpec>& pieces, std::uint16_t material) {
  if (!(std::isfinite(diameter) && diameter > 0.0)) {
    std::ostringstream os;
    os << diameter << " m must be positive and finite";
    throw PipeSpecError("geometry.diameter", os.str());
  }
  if (!inlet_point.allFinite())
    throw PipeSpecError("geometry.inlet_point", vec_str(inlet_point) + " must be finite");
  const double axis_norm = inlet_axis.norm();
  if (!(std::isfinite(axis_norm) && axis_norm > 0.0))
    throw PipeSpecError("geometry.inlet_axis",
                        vec_str(inlet_axis) + " must be a non-zero finite vector");
  if (pieces.empty()) throw PipeSpecError("geometry.segment", "the pipe needs a segment");

  PipeSystem pipe;
  pipe.radius = 0.5 * diameter;
  pipe.material = material;
  const double r = pipe.radius;
  Vec3 point = inlet_point;
  Vec3 axis = inlet_axis / axis_norm;
  double s = 0.0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const PipeSegmentSpec& spec = pieces[i];
    PipeSegment g;
    g.kind = spec.kind;
    g.s_begin = s;
    g.start = point;
    g.axis_in = axis;
    std::ostringstream os;
    if (spec.kind == PipeSegmentSpec::Kind::straight) {
      if (!(std::isfinite(spec.length) && spec.length > 0.0)) {
        os << "straight length " << spec.length << " m must be positive and finite";
        fail_piece(i, "length", os.str());
      }
      g.length = spec.length;
      g.end = point + spec.length * axis;
      g.axis_out = axis;
      g.s_end = s + spec.length;
    } else {
      const double R = spec.bend_radius;
      if (!(std::isfinite(R) && R > r)) {
        os << "bend radius " << R << " m must exceed pipe radius " << r << " m";
        fail_piece(i, "bend_radius", os.str());
      }
      if (!(std::isfinite(spec.angle) && spec.angle > 0.0 && spec.angle <= kPi)) {
        os << "bend angle " << spec.angle << " rad must be in (0, pi]";
        fail_piece(i, "angle", os.str());
      }
      const double turn_norm = spec.turn.norm();
      if (!(std::isfinite(turn_norm) && turn_norm > 0.0))
        fail_piece(i, "turn",
                   "bend turn " + vec_str(spec.turn) + " must be a non-zero finite vector");
      Vec3 turn = spec.turn / turn_norm;
      const double cos_ta = turn.dot(axis);
      if (std::abs(cos_ta) > kPerpendicularTolerance) {
        os << "bend turn " << vec_str(spec.turn) << " must be perpendicular to the axis "
           << vec_str(axis) << " (cosine " << cos_ta << ")";
        PipeSpecError e("geometry.segment[" + std::to_string(i) + "].turn", os.str());
        e.turn_not_perpendicular = true;
        e.turn = spec.turn, e.axis = axis, e.cosine = cos_ta;
        throw e;
      }
      if (cos_ta != 0.0) turn = (turn - cos_ta * axis).normalized();
      g.bend_radius = R;
      g.angle = spec.angle;
      g.bend_centre = point + R * turn;
      g.bend_normal = axis.cross(turn).normalized();
      g.radial_in = -turn;
      double ca, sa;
      cos_sin(spec.angle, ca, sa);
      g.radial_out = (ca * g.radial_in + sa * axis).normalized();
      g.axis_out = (ca * axis + sa * turn).normalized();
      g.end = g.bend_centre + R * g.radial_out;
      g.s_end = s + R * spec.angle;
    }
    pipe.segments.push_back(g);
    point = g.end;
    axis = g.axis_out;
    s = g.s_end;
  }
  pipe.total_length = s;
  pipe.inlet_point = pipe.segments.front().start;
  pipe.inlet_axis = pipe.segments.front().axis_in;
  pipe.outlet_point = pipe.segments.back().end;
  pipe.outlet_axis = pipe.segments.back().axis_out;
  return pipe;
}

namespace {

// The full answer for the nearest surface found by nearest_surface; the arc length (an
// atan2 in a bend) only `WithArcLength`.
template <bool WithArcLength>
void finish_query(const PipeSystem& pipe, const Vec3& p, const Nearest& best, PipeWallPoint& out) {
  const double r = pipe.radius;
  const PipeSegment& g = pipe.segments[static_cast<std::size_t>(best.seg)];
  // Recompute the winner with its geometry: the same code, so the same dist and qn.
  PieceGeometry geo;
  double dist = 0, qn = 0;
  eval_part<true>(pipe, best.seg, best.part, p, kInf, dist, qn, &geo);
  // dir: unit, from the centreline point towards the closest wall point. Where q came from a
  // projection and p is within rounding of the centreline, project once more so that the
  // rounding cannot tilt the normal out of the circle's plane.
  Vec3 dir = geo.q;
  double len = qn;
  if (geo.tangent != nullptr && len < 1e-6 * r) {
    dir -= dir.dot(*geo.tangent) * *geo.tangent;
    len = dir.norm();
  }
  if (len > 1e-100 * r) {
    dir *= 1.0 / len;
  } else if (geo.tangent != nullptr && best.part != Part::bend) {
    dir = any_perpendicular(*geo.tangent); // on a leg's centreline: any wall point will do
  } else {
    dir = (geo.c - g.bend_centre) / g.bend_radius; // on the bend's: the outer wall
  }
  out.closest = geo.c + r * dir;
  out.normal = -dir;
  out.signed_distance = qn < r ? -dist : dist;
  out.segment = best.seg;
  if constexpr (!WithArcLength) return;
  if (geo.bend_interior) {
    // phi_y >= 0 here (wedge test); abs() turns a -0.0 into +0.0 so atan2 cannot give -pi.
    const double phi = std::min(std::atan2(std::abs(geo.phi_y), geo.phi_x), g.angle);
    out.arc_length = g.s_begin + g.bend_radius * phi;
  } else {
    out.arc_length = geo.s;
  }
}

} // namespace

PipeWallPoint pipe_wall_query(const PipeSystem& pipe, const Vec3& p) {
  PipeWallPoint out;
  const Nearest best = nearest_surface(pipe, p);
  if (best.seg >= 0) finish_query<true>(pipe, p, best, out);
  return out;
}

bool pipe_wall_query_within(const PipeSystem& pipe, const Vec3& p, double reach,
                            PipeWallPoint& out) {
  out = PipeWallPoint{};
  const Nearest best = nearest_surface(pipe, p);
  if (best.seg < 0) {
    out.signed_distance = kInf;
    return false;
  }
  if (best.dist > reach) {
    out.signed_distance = best.qn < pipe.radius ? -best.dist : best.dist;
    out.segment = best.seg;
    return false;
  }
  finish_query<false>(pipe, p, best, out); // no arc length: the contact work needs none
  return true;
}

double pipe_signed_distance(const PipeSystem& pipe, const Vec3& p) {
  const Nearest best = nearest_surface(pipe, p);
  if (best.seg < 0) return kInf;
  return best.qn < pipe.radius ? -best.dist : best.dist;
}

std::size_t segment_at(const PipeSystem& pipe, double s) {
  const auto it = std::upper_bound(pipe.segments.begin(), pipe.segments.end(), s,
                                   [](double v, const PipeSegment& g) { return v < g.s_end; });
  return it == pipe.segments.end() ? pipe.segments.size() - 1
                                   : std::size_t(it - pipe.segments.begin());
}

std::string piece_name(const PipeSystem& pipe, std::size_t k) {
  const std::size_t n = pipe.segments.size();
  if (pipe.segments[k].kind == PipeSegmentSpec::Kind::bend) {
    int b = 0;
    for (std::size_t j = 0; j <= k; ++j)
      b += pipe.segments[j].kind == PipeSegmentSpec::Kind::bend;
    return "bend " + std::to_string(b);
  }
  if (k == 0) return "inlet leg";
  if (k + 1 == n) return "outlet leg";
  return "leg " + std::to_string(k + 1);
}

CentrelineFrame centreline_at(const PipeSystem& pipe, double s) {
  if (pipe.segments.empty()) return {pipe.inlet_point, pipe.inlet_axis};
  if (!(s > 0.0)) return {pipe.inlet_point, pipe.inlet_axis}; // also NaN
  if (s >= pipe.total_length) return {pipe.outlet_point, pipe.outlet_axis};
  const auto it = std::upper_bound(pipe.segments.begin(), pipe.segments.end(), s,
                                   [](double v, const PipeSegment& g) { return v < g.s_end; });
  const PipeSegment& g = it == pipe.segments.end() ? pipe.segments.back() : *it;
  const double local = s - g.s_begin;
  if (local <= 0.0) return {g.start, g.axis_in};
  if (g.kind == PipeSegmentSpec::Kind::straight)
    return {g.start + std::min(local, g.length) * g.axis_in, g.axis_in};
  const double phi = std::min(local / g.bend_radius, g.angle);
  double c, sn;
  cos_sin(phi, c, sn);
  const Vec3 radial = c * g.radial_in + sn * g.axis_in;
  return {g.bend_centre + g.bend_radius * radial, -sn * g.radial_in + c * g.axis_in};
}

Aabb pipe_bounds(const PipeSystem& pipe) {
  Aabb box;
  if (pipe.segments.empty()) {
    box.lo = box.hi = pipe.inlet_point;
    return box;
  }
  box.lo = Vec3::Constant(kInf);
  box.hi = Vec3::Constant(-kInf);
  const double r = pipe.radius;
  for (const PipeSegment& g : pipe.segments) {
    for (int k = 0; k < 3; ++k) {
      double lo, hi;
      if (g.kind == PipeSegmentSpec::Kind::straight) {
        // The end discs reach r sqrt(1 - a_k^2) either side of the centreline ends.
        const double ext = r * std::sqrt(std::max(0.0, 1.0 - g.axis_in[k] * g.axis_in[k]));
        lo = std::min(g.start[k], g.end[k]) - ext;
        hi = std::max(g.start[k], g.end[k]) + ext;
      } else {
        bend_extent(g, r, k, lo, hi);
      }
      box.lo[k] = std::min(box.lo[k], lo);
      box.hi[k] = std::max(box.hi[k], hi);
    }
  }
  return box;
}

PipeSystem build_single_bend_pipe(double diameter, double inlet_leg, double bend_radius,
                                  double outlet_leg, const Vec3& inlet_axis, const Vec3& turn,
                                  std::uint16_t material) {
  std::vector<PipeSegmentSpec> pieces(3);
  pieces[0].length = inlet_leg;
  pieces[1].kind = PipeSegmentSpec::Kind::bend;
  pieces[1].bend_radius = bend_radius;
  pieces[1].angle = 0.5 * M_PI;
  pieces[1].turn = turn;
  pieces[2].length = outlet_leg;
  return build_pipe(diameter, Vec3(0, 0, 0), inlet_axis, pieces, material);
}

} // namespace elbow
