// SPDX-License-Identifier: MIT
// Tests for the analytic pipe geometry (components/pipe_geometry.*): building the paper's
// three bend cases, input validation, and the wall query against independent references.
//
// Tolerances. Distances and wall points are compared to 1e-12 of the pipe radius r: every
// distance is formed as a difference of lengths of order r (or of coordinates of order 1 m),
// so double rounding leaves errors of a few 1e-16 m whatever the distance itself is; 1e-12 r
// (2.5e-14 m) is ~100x that and would still catch any formula error. Unit vectors (normals,
// tangents) are compared to 1e-12 absolute for the same reason.
#include "components/pipe_geometry.hpp"

#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace elbow;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDiameter = 0.05;   // paper: D = 50 mm
constexpr double kRadius = 0.025;    // r = D/2
constexpr double kBendRadius = 0.05; // paper: R/D = 1
constexpr double kInletLeg = 0.5, kOutletLeg = 1.0;
constexpr double kTol = 1e-12; // relative to r (see the header comment)

PipeSegmentSpec leg(double length) {
  PipeSegmentSpec s;
  s.kind = PipeSegmentSpec::Kind::straight;
  s.length = length;
  return s;
}

PipeSegmentSpec bend(double radius, double angle, const Vec3& turn) {
  PipeSegmentSpec s;
  s.kind = PipeSegmentSpec::Kind::bend;
  s.bend_radius = radius;
  s.angle = angle;
  s.turn = turn;
  return s;
}

struct PaperCase {
  const char* name;
  Vec3 inlet_axis;
  Vec3 turn;
};

// docs/cases.md, "Pipes": H-V (horizontal inlet, turns up), V-H (vertical inlet, turns
// horizontal), H-H (bend in the horizontal plane).
const PaperCase kCases[] = {{"H-V", Vec3(1, 0, 0), Vec3(0, 0, 1)},
                            {"V-H", Vec3(0, 0, 1), Vec3(1, 0, 0)},
                            {"H-H", Vec3(1, 0, 0), Vec3(0, 1, 0)}};

PipeSystem paper_pipe(const PaperCase& c, const Vec3& inlet = Vec3::Zero()) {
  return build_pipe(kDiameter, inlet, c.inlet_axis,
                    {leg(kInletLeg), bend(kBendRadius, kPi / 2, c.turn), leg(kOutletLeg)}, 1);
}

// Two pipes in general orientation: mixed bend angles (60, 180, 30 and 90, 45 degrees),
// different bend radii, one ending and one starting with a bend (so the open-end
// extension of a bend is exercised). Turns are made perpendicular by the test's own
// bookkeeping of the axis, so build_pipe sees them off by rounding only (and repairs it).
PipeSystem general_pipe(int which) {
  std::mt19937_64 rng(1234 + which);
  std::normal_distribution<double> g(0.0, 1.0);
  auto random_unit = [&] { return Vec3(g(rng), g(rng), g(rng)).normalized(); };
  const Vec3 inlet(0.3 * g(rng), 0.3 * g(rng), 0.3 * g(rng));
  Vec3 axis = random_unit();
  const Vec3 axis0 = axis;
  std::vector<PipeSegmentSpec> pieces;
  auto add_bend = [&](double radius, double angle) {
    Vec3 t = random_unit();
    t = (t - t.dot(axis) * axis).normalized();
    pieces.push_back(bend(radius, angle, t));
    axis = std::cos(angle) * axis + std::sin(angle) * t;
  };
  if (which == 0) {
    pieces.push_back(leg(0.3));
    add_bend(0.08, kPi / 3);
    pieces.push_back(leg(0.2));
    add_bend(0.05, kPi);
    pieces.push_back(leg(0.15));
    add_bend(0.1, kPi / 6);
  } else {
    add_bend(0.06, kPi / 2);
    pieces.push_back(leg(0.25));
    add_bend(0.04, kPi / 4);
    pieces.push_back(leg(0.1));
  }
  return build_pipe(kDiameter, inlet, axis0, pieces, 2);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

double max_abs_diff(const Vec3& a, const Vec3& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// ---- Independent references ---------------------------------------------------------------

struct Ref {
  double dist = kInf;
  Vec3 closest = Vec3::Zero();
  Vec3 normal = Vec3::Zero(); // surface normal at closest, into the pipe
  int seg = -1;
};

// Closed form for the lateral wall of the cylinder o + u a, u in [umin, umax], radius r,
// through an own orthonormal frame and polar angle (a different path from the engine's).
Ref ref_cylinder(const Vec3& p, const Vec3& o, const Vec3& a, double umin, double umax, double r) {
  const Vec3 helper = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 b1 = (helper - helper.dot(a) * a).normalized();
  const Vec3 b2 = a.cross(b1);
  const Vec3 w = p - o;
  const double th = std::atan2(w.dot(b2), w.dot(b1));
  const double uc = std::clamp(w.dot(a), umin, umax);
  Ref out;
  out.normal = -(std::cos(th) * b1 + std::sin(th) * b2);
  out.closest = o + uc * a - r * out.normal;
  out.dist = (p - out.closest).norm();
  return out;
}

// Brute force for the torus section: dense sampling of the parametric surface
// x(phi, theta) = C + (R + r cos theta) e(phi) + r sin theta n, phi in [0, angle], then a
// projected Newton iteration on |x - p|^2 / 2 from the best sample (and from the best
// samples on each end rim, with phi pinned), taking the smallest result.
Ref ref_torus(const Vec3& p, const PipeSegment& g, double r) {
  const Vec3 C = g.bend_centre;
  const double R = g.bend_radius, A = g.angle;
  const Vec3 e0 = (g.start - C).normalized();
  const Vec3 e1 = g.axis_in;
  const Vec3 n = e0.cross(e1).normalized();
  auto X = [&](double ph, double th) {
    return Vec3(C + (R + r * std::cos(th)) * (std::cos(ph) * e0 + std::sin(ph) * e1) +
                r * std::sin(th) * n);
  };
  auto F = [&](double ph, double th) { return 0.5 * (X(ph, th) - p).squaredNorm(); };

  constexpr int kNp = 96, kNt = 64;
  double best_f = kInf, best_ph = 0, best_th = 0;
  double rim_f[2] = {kInf, kInf}, rim_th[2] = {0, 0};
  for (int i = 0; i <= kNp; ++i) {
    const double ph = i == kNp ? A : A * i / kNp;
    for (int j = 0; j < kNt; ++j) {
      const double th = 2 * kPi * j / kNt;
      const double f = F(ph, th);
      if (f < best_f) best_f = f, best_ph = ph, best_th = th;
      if (i == 0 && f < rim_f[0]) rim_f[0] = f, rim_th[0] = th;
      if (i == kNp && f < rim_f[1]) rim_f[1] = f, rim_th[1] = th;
    }
  }

  // pin: -1 free phi, 0 pinned at 0, 1 pinned at A
  auto newton = [&](double ph, double th, int pin) {
    double f = F(ph, th);
    for (int it = 0; it < 100; ++it) {
      const double cp = std::cos(ph), sp = std::sin(ph), ct = std::cos(th), st = std::sin(th);
      const Vec3 e = cp * e0 + sp * e1, t = -sp * e0 + cp * e1;
      const Vec3 d = C + (R + r * ct) * e + r * st * n - p;
      const Vec3 xp = (R + r * ct) * t, xt = r * (-st * e + ct * n);
      const Vec3 xpp = -(R + r * ct) * e, xtt = -r * (ct * e + st * n), xpt = -r * st * t;
      const double g0 = d.dot(xp), g1 = d.dot(xt);
      const double h00 = xp.dot(xp) + d.dot(xpp), h01 = xp.dot(xt) + d.dot(xpt),
                   h11 = xt.dot(xt) + d.dot(xtt);
      bool free_phi = pin < 0;
      if (free_phi && ((ph <= 0 && g0 > 0) || (ph >= A && g0 < 0))) free_phi = false;
      double dph = 0, dth = 0;
      if (free_phi) {
        const double det = h00 * h11 - h01 * h01;
        if (h00 > 0 && det > 0) {
          dph = -(h11 * g0 - h01 * g1) / det;
          dth = -(-h01 * g0 + h00 * g1) / det;
        } else {
          dph = -g0 / (R * R);
          dth = -g1 / (r * r);
        }
      } else {
        dth = h11 > 0 ? -g1 / h11 : -g1 / (r * r);
      }
      // Far from the minimum: backtrack on F. Close to it F is flat to rounding, so take
      // plain Newton steps (quadratic convergence) and stop once they stall.
      const bool close = std::abs(dph) < 1e-4 && std::abs(dth) < 1e-4;
      double step = 1.0, nf = kInf, nph = ph, nth = th;
      for (int ls = 0; ls < 60; ++ls, step *= 0.5) {
        nph = std::clamp(ph + step * dph, 0.0, A);
        nth = th + step * dth;
        nf = F(nph, nth);
        if (close || nf <= f) break;
      }
      if (!close && !(nf <= f)) break;
      const bool done = std::abs(nph - ph) < 1e-15 && std::abs(nth - th) < 1e-15;
      ph = nph, th = nth, f = nf;
      if (done) break;
    }
    Ref out;
    out.closest = X(ph, th);
    out.normal = -(std::cos(th) * (std::cos(ph) * e0 + std::sin(ph) * e1) + std::sin(th) * n);
    out.dist = (p - out.closest).norm();
    return out;
  };
  Ref best = newton(best_ph, best_th, -1);
  for (int k = 0; k < 2; ++k) {
    const Ref rim = newton(k == 0 ? 0.0 : A, rim_th[k], k);
    if (rim.dist < best.dist) best = rim;
  }
  return best;
}

// Distance from p to the centreline of one piece (arc: dense sampling + golden section).
double ref_centreline_distance(const Vec3& p, const PipeSegment& g, bool open_before,
                               bool open_after) {
  if (g.kind == PipeSegmentSpec::Kind::straight) {
    const double u = std::clamp((p - g.start).dot(g.axis_in), open_before ? -kInf : 0.0,
                                open_after ? kInf : g.length);
    return (p - (g.start + u * g.axis_in)).norm();
  }
  const Vec3 C = g.bend_centre;
  const Vec3 e0 = (g.start - C).normalized(), e1 = g.axis_in;
  auto dist = [&](double ph) {
    return (p - (C + g.bend_radius * (std::cos(ph) * e0 + std::sin(ph) * e1))).norm();
  };
  constexpr int kN = 720;
  int bi = 0;
  double bd = kInf;
  for (int i = 0; i <= kN; ++i) {
    const double d = dist(g.angle * i / kN);
    if (d < bd) bd = d, bi = i;
  }
  double a = g.angle * std::max(bi - 1, 0) / kN, b = g.angle * std::min(bi + 1, kN) / kN;
  const double gr = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 200 && b - a > 1e-15; ++it) {
    const double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    if (dist(x1) < dist(x2))
      b = x2;
    else
      a = x1;
  }
  double d = std::min(bd, dist(0.5 * (a + b)));
  // The open-ended pieces continue as straight legs.
  if (open_before)
    d = std::min(d,
                 (p - (g.start + std::min((p - g.start).dot(g.axis_in), 0.0) * g.axis_in)).norm());
  if (open_after)
    d = std::min(d, (p - (g.end + std::max((p - g.end).dot(g.axis_out), 0.0) * g.axis_out)).norm());
  return d;
}

struct RefPipe {
  Ref best;
  bool ambiguous = false; // another, distinct wall point is as near (within 1e-10 r)
  std::vector<int> tied;  // pieces whose wall point coincides with best (seams)
  bool inside = false;
  double centre_dist = kInf;
};

RefPipe ref_pipe(const PipeSystem& pipe, const Vec3& p) {
  const double r = pipe.radius;
  const auto& segs = pipe.segments;
  const int n = static_cast<int>(segs.size());
  std::vector<Ref> cands;
  if (segs.front().kind == PipeSegmentSpec::Kind::bend) {
    Ref c = ref_cylinder(p, segs.front().start, segs.front().axis_in, -kInf, 0.0, r);
    c.seg = 0;
    cands.push_back(c);
  }
  for (int i = 0; i < n; ++i) {
    const PipeSegment& g = segs[i];
    Ref c = g.kind == PipeSegmentSpec::Kind::straight
                ? ref_cylinder(p, g.start, g.axis_in, i == 0 ? -kInf : 0.0,
                               i == n - 1 ? kInf : g.length, r)
                : ref_torus(p, g, r);
    c.seg = i;
    cands.push_back(c);
  }
  if (segs.back().kind == PipeSegmentSpec::Kind::bend) {
    Ref c = ref_cylinder(p, segs.back().end, segs.back().axis_out, 0.0, kInf, r);
    c.seg = n - 1;
    cands.push_back(c);
  }
  RefPipe out;
  for (const Ref& c : cands)
    if (c.dist < out.best.dist) out.best = c;
  for (const Ref& c : cands) {
    if (c.dist > out.best.dist + 1e-10 * r) continue;
    if ((c.closest - out.best.closest).norm() > 1e-8 * r)
      out.ambiguous = true;
    else
      out.tied.push_back(c.seg);
  }
  for (int i = 0; i < n; ++i)
    out.centre_dist =
        std::min(out.centre_dist, ref_centreline_distance(p, segs[i], i == 0, i == n - 1));
  out.inside = out.centre_dist < r;
  return out;
}

// ---- Test point generators ------------------------------------------------------------------

// Centreline point and tangent at s, continuing straight beyond the open ends.
CentrelineFrame extended_centreline(const PipeSystem& pipe, double s) {
  if (s < 0) return {pipe.inlet_point + s * pipe.inlet_axis, pipe.inlet_axis};
  if (s > pipe.total_length)
    return {pipe.outlet_point + (s - pipe.total_length) * pipe.outlet_axis, pipe.outlet_axis};
  return centreline_at(pipe, s);
}

// A point at distance rho from the centreline point at s, in its normal plane.
Vec3 offset_point(const PipeSystem& pipe, double s, double rho, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const CentrelineFrame f = extended_centreline(pipe, s);
  Vec3 v(g(rng), g(rng), g(rng));
  v = (v - v.dot(f.tangent) * f.tangent).normalized();
  return f.point + rho * v;
}

std::vector<double> seams(const PipeSystem& pipe) {
  std::vector<double> s{0.0};
  for (const PipeSegment& g : pipe.segments)
    s.push_back(g.s_end);
  return s;
}

std::vector<Vec3> test_points(const PipeSystem& pipe, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double r = pipe.radius, L = pipe.total_length;
  std::vector<Vec3> pts;
  // Along the whole (extended) pipe, inside and outside the wall.
  for (int i = 0; i < 250; ++i)
    pts.push_back(
        offset_point(pipe, -3 * r + (L + 6 * r) * u01(rng), r * (0.02 + 2.5 * u01(rng)), rng));
  // Near every seam, and exactly on the seam planes.
  for (double s0 : seams(pipe)) {
    for (int i = 0; i < 50; ++i)
      pts.push_back(
          offset_point(pipe, s0 + r * (3 * u01(rng) - 1.5), r * (0.02 + 2 * u01(rng)), rng));
    for (int i = 0; i < 15; ++i)
      pts.push_back(offset_point(pipe, s0, r * 2 * u01(rng), rng));
  }
  // Anywhere in the padded bounding box.
  const Aabb box = pipe_bounds(pipe);
  for (int i = 0; i < 150; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = box.lo[k] - 2 * r + (box.hi[k] - box.lo[k] + 4 * r) * u01(rng);
    pts.push_back(p);
  }
  return pts;
}

// Compares pipe_wall_query with the brute-force reference on many points.
void check_against_reference(const PipeSystem& pipe, std::uint64_t seed) {
  const double r = pipe.radius;
  double worst_sd = 0, worst_closest = 0, worst_normal = 0, worst_identity = 0;
  int compared = 0, ambiguous = 0, bad_sign = 0, bad_segment = 0;
  Vec3 worst_point = Vec3::Zero(), worst_closest_point = Vec3::Zero();
  for (const Vec3& p : test_points(pipe, seed)) {
    const PipeWallPoint q = pipe_wall_query(pipe, p);
    const RefPipe ref = ref_pipe(pipe, p);
    const double ref_sd = ref.inside ? -ref.best.dist : ref.best.dist;
    if (std::abs(std::abs(q.signed_distance) - ref.best.dist) > worst_sd) {
      worst_sd = std::abs(std::abs(q.signed_distance) - ref.best.dist);
      worst_point = p;
    }
    if (std::abs(ref.best.dist) > 1e-9 * r && (q.signed_distance < 0) != (ref_sd < 0)) ++bad_sign;
    // p = closest - signed_distance * normal holds for every answer off the centreline.
    worst_identity =
        std::max(worst_identity, max_abs_diff(q.closest - q.signed_distance * q.normal, p));
    if (ref.ambiguous) {
      ++ambiguous;
      continue;
    }
    ++compared;
    if (max_abs_diff(q.closest, ref.best.closest) > worst_closest) {
      worst_closest = max_abs_diff(q.closest, ref.best.closest);
      worst_closest_point = p;
    }
    worst_normal = std::max(worst_normal, max_abs_diff(q.normal, ref.best.normal));
    if (std::find(ref.tied.begin(), ref.tied.end(), q.segment) == ref.tied.end()) ++bad_segment;
  }
  CAPTURE(worst_point.transpose());
  CAPTURE(worst_closest_point.transpose());
  CHECK(worst_sd <= kTol * r);
  CHECK(worst_closest <= kTol * r);
  CHECK(worst_normal <= kTol);
  CHECK(worst_identity <= kTol * r);
  CHECK(bad_sign == 0);
  CHECK(bad_segment == 0);
  // The reference is decisive for almost every point (ambiguity needs two distinct wall
  // points equally near, e.g. on a bend axis).
  CHECK(compared > 20 * ambiguous);
}

} // namespace

TEST_CASE("build_pipe resolves the paper's three bend cases") {
  // The frames follow from the spec by a few exact operations and one sum per point, so
  // they are compared to 1e-15 m (a few ulps at 1 m); the 90 degree turn is exact.
  for (const PaperCase& c : kCases) {
    CAPTURE(c.name);
    const Vec3 inlet(0.1, -0.2, 0.3);
    const PipeSystem pipe = paper_pipe(c, inlet);
    REQUIRE(pipe.segments.size() == 3);
    CHECK(pipe.radius == kRadius);
    CHECK(pipe.material == 1);
    const Vec3 a = c.inlet_axis, t = c.turn;
    const PipeSegment& in = pipe.segments[0];
    const PipeSegment& b = pipe.segments[1];
    const PipeSegment& out = pipe.segments[2];
    CHECK(in.kind == PipeSegmentSpec::Kind::straight);
    CHECK(b.kind == PipeSegmentSpec::Kind::bend);
    CHECK(out.kind == PipeSegmentSpec::Kind::straight);
    CHECK(in.s_begin == 0.0);
    CHECK(in.s_end == kInletLeg);
    CHECK(b.s_begin == kInletLeg);
    CHECK(b.s_end == doctest::Approx(kInletLeg + kBendRadius * kPi / 2).epsilon(1e-15));
    CHECK(out.s_begin == b.s_end);
    CHECK(pipe.total_length == doctest::Approx(b.s_end + kOutletLeg).epsilon(1e-15));
    CHECK(max_abs_diff(b.start, inlet + kInletLeg * a) <= 1e-15);
    CHECK(max_abs_diff(b.bend_centre, inlet + kInletLeg * a + kBendRadius * t) <= 1e-15);
    CHECK(max_abs_diff(b.bend_normal, a.cross(t)) == 0.0);
    CHECK(b.axis_in == a);
    CHECK(b.axis_out == t); // exact: the quarter turn uses cos = 0, sin = 1
    CHECK(out.axis_in == t);
    const Vec3 bend_end = inlet + (kInletLeg + kBendRadius) * a + kBendRadius * t;
    CHECK(max_abs_diff(b.end, bend_end) <= 1e-15);
    CHECK(max_abs_diff(out.start, bend_end) <= 1e-15);
    CHECK(max_abs_diff(pipe.outlet_point, bend_end + kOutletLeg * t) <= 1e-15);
    CHECK(pipe.outlet_axis == t);
    CHECK(pipe.inlet_point == inlet);
    CHECK(pipe.inlet_axis == a);
  }
  // The inlet axis is normalised.
  const PipeSystem p = build_pipe(kDiameter, Vec3::Zero(), Vec3(0, 3, 0), {leg(1.0)}, 0);
  CHECK(p.inlet_axis == Vec3(0, 1, 0));
}

TEST_CASE("build_pipe rejects bad input with a message naming the piece") {
  const Vec3 x(1, 0, 0), z(0, 0, 1);
  auto build = [&](std::vector<PipeSegmentSpec> pieces, double d = kDiameter,
                   Vec3 axis = Vec3(1, 0, 0)) {
    return [=] { build_pipe(d, Vec3::Zero(), axis, pieces, 0); };
  };
  CHECK(error_of(build({leg(0.5), leg(0.1), bend(0.02, kPi / 2, z)})) ==
        "geometry.segment[2].bend_radius: bend radius 0.02 m must exceed pipe radius 0.025 m");
  // R must exceed r strictly (R = r pinches the torus to a point on its axis).
  CHECK(error_of(build({bend(kRadius, kPi / 2, z)})).find("segment[0].bend_radius: bend radius") !=
        std::string::npos);
  for (double angle : {0.0, -0.1, kPi * (1 + 1e-12), std::nan("")}) {
    CAPTURE(angle);
    CHECK(error_of(build({leg(0.5), bend(0.05, angle, z)})).find("segment[1].angle: bend angle") !=
          std::string::npos);
  }
  CHECK_NOTHROW(build({leg(0.5), bend(0.05, kPi, z)})());
  // The turn direction: zero, parallel and visibly skew are errors; rounding-level skew is
  // repaired (within 1e-9 of perpendicular).
  CHECK(error_of(build({bend(0.05, 1.0, Vec3::Zero())})).find("segment[0].turn: bend turn") !=
        std::string::npos);
  CHECK(error_of(build({bend(0.05, 1.0, x)})).find("perpendicular") != std::string::npos);
  CHECK(error_of(build({leg(1), bend(0.05, 1.0, z + 1e-6 * x)})).find("segment[1]") !=
        std::string::npos);
  const PipeSystem repaired =
      build_pipe(kDiameter, Vec3::Zero(), x, {bend(0.05, kPi / 2, z + 1e-11 * x)}, 0);
  CHECK(std::abs(repaired.segments[0].bend_normal.dot(x)) <= 1e-15);
  CHECK(std::abs(repaired.outlet_axis.norm() - 1.0) <= 1e-15);
  CHECK(max_abs_diff(repaired.outlet_axis, z) <= 1e-15);
  for (double len : {0.0, -1.0, kInf, std::nan("")}) {
    CAPTURE(len);
    CHECK(error_of(build({leg(0.5), leg(len)})).find("segment[1].length: straight length") !=
          std::string::npos);
  }
  for (double d : {0.0, -0.05, std::nan("")})
    CHECK(error_of(build({leg(0.5)}, d)).find("geometry.diameter") != std::string::npos);
  CHECK(error_of(build({leg(0.5)}, kDiameter, Vec3::Zero())).find("geometry.inlet_axis") !=
        std::string::npos);
  CHECK(error_of(build({})).find("geometry.segment") != std::string::npos);
}

TEST_CASE("wall query matches exact closed forms inside each piece") {
  // Points built from a piece's own parameters (axial position or bend angle, polar angle
  // theta, distance rho from the centreline), away from seams, inside and just outside the
  // wall: their exact answer is known in closed form (distance rho - r, wall point at rho = r
  // on the same ray, segment, arc length), independent of the engine's formulas.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const PaperCase& c : kCases) {
    CAPTURE(c.name);
    const PipeSystem pipe = paper_pipe(c);
    const double r = kRadius;
    const Vec3 a = c.inlet_axis, t = c.turn, n = a.cross(t);
    for (int i = 0; i < 400; ++i) {
      const double rho = r * (0.02 + 1.38 * u01(rng));
      const double th = 2 * kPi * u01(rng);
      Vec3 p, closest, normal;
      int seg;
      double s;
      const int piece = i % 3;
      if (piece == 1) { // bend: e(phi) = -cos(phi) t + sin(phi) a about C = 0.5 a + R t
        const double phi = (kPi / 2) * (0.05 + 0.9 * u01(rng));
        const Vec3 C = kInletLeg * a + kBendRadius * t;
        const Vec3 e = -std::cos(phi) * t + std::sin(phi) * a;
        const Vec3 dir = std::cos(th) * e + std::sin(th) * n;
        p = C + kBendRadius * e + rho * dir;
        closest = C + kBendRadius * e + r * dir;
        normal = -dir;
        seg = 1;
        s = kInletLeg + kBendRadius * phi;
      } else { // legs, at least 3 r from the seam
        const Vec3 axis = piece == 0 ? a : t;
        const Vec3 b1 = piece == 0 ? t : a; // both perpendicular to axis, with n
        const Vec3 o = piece == 0 ? Vec3::Zero() : Vec3(kInletLeg * a + kBendRadius * (a + t));
        const double len = piece == 0 ? kInletLeg : kOutletLeg;
        const double u = piece == 0 ? (len - 3 * r) * u01(rng) : 3 * r + (len - 3 * r) * u01(rng);
        const Vec3 dir = std::cos(th) * b1 + std::sin(th) * n;
        p = o + u * axis + rho * dir;
        closest = o + u * axis + r * dir;
        normal = -dir;
        seg = piece == 0 ? 0 : 2;
        s = piece == 0 ? u : pipe.segments[2].s_begin + u;
      }
      const PipeWallPoint q = pipe_wall_query(pipe, p);
      CAPTURE(p.transpose());
      CHECK(q.segment == seg);
      CHECK(std::abs(q.signed_distance - (rho - r)) <= kTol * r);
      CHECK(max_abs_diff(q.closest, closest) <= kTol * r);
      CHECK(max_abs_diff(q.normal, normal) <= kTol);
      CHECK(std::abs(q.normal.norm() - 1.0) <= 1e-15);
      CHECK(std::abs(q.arc_length - s) <= kTol * pipe.total_length);
    }
  }
}

TEST_CASE("wall query agrees with brute-force surface sampling, including seams") {
  // Reference: per piece, the cylinder in closed form and the torus section by dense
  // sampling plus Newton; nearest piece over the pipe (with the open ends extended), inside
  // when within r of the centreline (itself by sampling + golden section). Newton converges
  // to rounding level, so 1e-12 r holds; points where two distinct wall points tie are only
  // checked for the distance.
  std::uint64_t seed = 100;
  for (const PaperCase& c : kCases) {
    CAPTURE(c.name);
    check_against_reference(paper_pipe(c, Vec3(-0.3, 0.7, 0.2)), ++seed);
  }
  for (int which = 0; which < 2; ++which) {
    CAPTURE(which);
    check_against_reference(general_pipe(which), ++seed);
  }
}

TEST_CASE("seams: continuous answer, one owner on each side") {
  // The signed distance is 1-Lipschitz (|sd(p) - sd(p')| <= |p - p'|), checked across each
  // interior seam plane for steps down to 1e-11 m with rounding slack 1e-12 r. The wall point
  // moves at most (R + r)/(R - rho) times the step and the normal at most that over the
  // smallest curvature radius R - r; we allow 3x and the curvature bound.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int which = 0; which < 5; ++which) {
    const PipeSystem pipe = which < 3 ? paper_pipe(kCases[which]) : general_pipe(which - 3);
    CAPTURE(which);
    const double r = pipe.radius;
    double min_curv_radius = kInf;
    for (const PipeSegment& g : pipe.segments)
      if (g.kind == PipeSegmentSpec::Kind::bend)
        min_curv_radius = std::min(min_curv_radius, g.bend_radius - r);
    for (std::size_t k = 1; k < pipe.segments.size(); ++k) {
      const double s0 = pipe.segments[k].s_begin;
      const Vec3 t = pipe.segments[k].axis_in;
      for (double rho_r : {0.3, 0.9, 0.999, 1.001, 1.2, 1.5}) {
        const Vec3 p0 = offset_point(pipe, s0, rho_r * r, rng);
        const PipeWallPoint q0 = pipe_wall_query(pipe, p0);
        const PipeWallPoint q0b = pipe_wall_query(pipe, p0);
        CHECK(q0.segment == q0b.segment); // deterministic
        CHECK(q0.signed_distance == q0b.signed_distance);
        CHECK((q0.segment == int(k) - 1 || q0.segment == int(k)));
        CHECK(std::abs(q0.arc_length - s0) <= kTol * pipe.total_length);
        for (double eps : {1e-3 * r, 1e-6, 1e-9, 1e-11}) {
          for (double sign : {-1.0, 1.0}) {
            const PipeWallPoint q = pipe_wall_query(pipe, p0 + sign * eps * t);
            CAPTURE(rho_r);
            CAPTURE(eps);
            CHECK(std::abs(q.signed_distance - q0.signed_distance) <= eps + kTol * r);
            const double moved = (q.closest - q0.closest).norm();
            CHECK(moved <= 3 * eps + kTol * r);
            CHECK((q.normal - q0.normal).norm() <= moved / min_curv_radius + kTol);
            // Upstream of the seam plane the upstream piece owns the point, downstream the
            // downstream one (above rounding level).
            // (Below ~1e-7 m the two pieces' distances differ by eps^2 / (2 |sd|), under the
            // rounding of coordinates of order 1 m: a tie, with the same answer either way.)
            if (eps >= 1e-6) CHECK(q.segment == (sign < 0 ? int(k) - 1 : int(k)));
          }
        }
      }
    }
  }
}

TEST_CASE("inside/outside classification") {
  // A point 1e-9 r inside or outside the wall (far above the 1e-16 m rounding) must get the
  // right sign, at any arc length including the seams; the centreline is at depth r.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const PaperCase& c : kCases) {
    CAPTURE(c.name);
    const PipeSystem pipe = paper_pipe(c);
    const double r = pipe.radius;
    std::vector<double> ss = seams(pipe);
    for (int i = 0; i < 300; ++i)
      ss.push_back(pipe.total_length * u01(rng));
    for (double s : ss) {
      CAPTURE(s);
      CHECK(pipe_signed_distance(pipe, offset_point(pipe, s, r * (1 - 1e-9), rng)) < 0);
      CHECK(pipe_signed_distance(pipe, offset_point(pipe, s, r * (1 + 1e-9), rng)) > 0);
      CHECK(std::abs(pipe_signed_distance(pipe, centreline_at(pipe, s).point) + r) <= kTol * r);
      const double rho = 1.4 * r * u01(rng); // beyond ~1.5 r the bend's inner side meets
                                             // the other pieces' walls
      CHECK(std::abs(pipe_signed_distance(pipe, offset_point(pipe, s, rho, rng)) - (rho - r)) <=
            kTol * r);
    }
    // Far from the pipe: outside.
    const Aabb box = pipe_bounds(pipe);
    CHECK(pipe_signed_distance(pipe, box.hi + Vec3(1, 1, 1)) > 0);
  }
}

TEST_CASE("points beyond the open inlet and outlet see the end legs extended") {
  // A particle just past the outlet (or behind the inlet) still sees a cylinder wall, owned
  // by the end piece; its arc length continues past total_length (or below 0).
  for (int which = 0; which < 3; ++which) {
    const PipeSystem pipe =
        which == 0 ? paper_pipe(kCases[0]) : general_pipe(which - 1); // 1: ends with a bend,
    CAPTURE(which);                                                   // 2: starts with one
    const double r = pipe.radius;
    const int last = static_cast<int>(pipe.segments.size()) - 1;
    std::mt19937_64 rng(17 + which);
    for (double beyond : {1e-9, 0.01, 0.3}) {
      for (double rho_r : {0.0, 0.4, 0.8, 1.2}) {
        const Vec3 po = offset_point(pipe, pipe.total_length + beyond, rho_r * r, rng);
        const PipeWallPoint qo = pipe_wall_query(pipe, po);
        CHECK(qo.segment == last);
        CHECK(std::abs(qo.signed_distance - (rho_r - 1) * r) <= kTol * r);
        CHECK(std::abs(qo.arc_length - (pipe.total_length + beyond)) <= kTol * pipe.total_length);
        CHECK(std::abs(qo.normal.dot(pipe.outlet_axis)) <= kTol);
        const Vec3 pi = offset_point(pipe, -beyond, rho_r * r, rng);
        const PipeWallPoint qi = pipe_wall_query(pipe, pi);
        CHECK(qi.segment == 0);
        CHECK(std::abs(qi.signed_distance - (rho_r - 1) * r) <= kTol * r);
        CHECK(std::abs(qi.arc_length + beyond) <= kTol * pipe.total_length);
      }
    }
  }
  // A single straight leg is an infinite cylinder.
  const PipeSystem one = build_pipe(kDiameter, Vec3::Zero(), Vec3(0, 0, 1), {leg(0.2)}, 0);
  CHECK(pipe_signed_distance(one, Vec3(0.01, 0, -5)) == doctest::Approx(-0.015));
  CHECK(pipe_signed_distance(one, Vec3(0, 0.03, 7)) == doctest::Approx(0.005));
}

TEST_CASE("a point on the centreline gets a deterministic perpendicular normal") {
  // All wall points are equally near: any is right, but the answer must be a valid one
  // (unit normal perpendicular to the axis, wall point at distance r) and repeatable.
  const PipeSystem pipe = paper_pipe(kCases[0]);
  const double r = pipe.radius;
  for (double s :
       {0.0, 0.2, 0.5, 0.5 + kBendRadius * kPi / 4, pipe.total_length - 0.1, pipe.total_length}) {
    CAPTURE(s);
    const CentrelineFrame f = centreline_at(pipe, s);
    const PipeWallPoint q = pipe_wall_query(pipe, f.point);
    const PipeWallPoint q2 = pipe_wall_query(pipe, f.point);
    CHECK(std::abs(q.signed_distance + r) <= kTol * r);
    CHECK(std::abs(q.normal.norm() - 1) <= 1e-15);
    CHECK(std::abs(q.normal.dot(f.tangent)) <= kTol);
    CHECK(std::abs((q.closest - f.point).norm() - r) <= kTol * r);
    CHECK(q.normal == q2.normal);
    CHECK(q.closest == q2.closest);
  }
}

TEST_CASE("pipe_signed_distance is the full query's signed distance, bit for bit") {
  for (int which = 0; which < 5; ++which) {
    const PipeSystem pipe = which < 3 ? paper_pipe(kCases[which]) : general_pipe(which - 3);
    for (const Vec3& p : test_points(pipe, 300 + which))
      CHECK(pipe_signed_distance(pipe, p) == pipe_wall_query(pipe, p).signed_distance);
  }
}

TEST_CASE("centreline_at") {
  for (const PaperCase& c : kCases) {
    CAPTURE(c.name);
    const Vec3 inlet(0.1, 0.2, -0.3);
    const PipeSystem pipe = paper_pipe(c, inlet);
    // End points are returned exactly, and s is clamped.
    CHECK(centreline_at(pipe, 0.0).point == pipe.inlet_point);
    CHECK(centreline_at(pipe, 0.0).tangent == pipe.inlet_axis);
    CHECK(centreline_at(pipe, -1.0).point == pipe.inlet_point);
    CHECK(centreline_at(pipe, pipe.total_length).point == pipe.outlet_point);
    CHECK(centreline_at(pipe, pipe.total_length).tangent == pipe.outlet_axis);
    CHECK(centreline_at(pipe, pipe.total_length + 1).point == pipe.outlet_point);
    // Bend midpoint against the independent arc formula (1e-15 m: one rounding per term).
    const Vec3 a = c.inlet_axis, t = c.turn;
    const double phi = kPi / 4;
    const CentrelineFrame mid = centreline_at(pipe, kInletLeg + kBendRadius * phi);
    const Vec3 C = inlet + kInletLeg * a + kBendRadius * t;
    CHECK(max_abs_diff(mid.point, C + kBendRadius * (-std::cos(phi) * t + std::sin(phi) * a)) <=
          1e-15);
    CHECK(max_abs_diff(mid.tangent, std::sin(phi) * t + std::cos(phi) * a) <= 1e-15);
    // Continuous at the seams (the step is 1e-12 m; positions move by at most that).
    for (const PipeSegment& g : pipe.segments) {
      const CentrelineFrame at = centreline_at(pipe, g.s_begin);
      CHECK(at.point == g.start);
      const CentrelineFrame before = centreline_at(pipe, g.s_begin - 1e-12);
      CHECK(max_abs_diff(before.point, at.point) <= 2e-12);
      CHECK(max_abs_diff(before.tangent, at.tangent) <= 1e-10);
    }
    // The query's arc length of a point in the normal plane at s is s.
    std::mt19937_64 rng(19);
    for (int i = 0; i <= 50; ++i) {
      const double s = pipe.total_length * i / 50;
      const PipeWallPoint q = pipe_wall_query(pipe, offset_point(pipe, s, 0.5 * kRadius, rng));
      CHECK(std::abs(q.arc_length - s) <= kTol * pipe.total_length);
      CHECK(std::abs(centreline_at(pipe, s).tangent.norm() - 1) <= 1e-15);
    }
  }
}

TEST_CASE("pipe_bounds is the exact box of the pipe volume") {
  {
    // H-V from the origin: inlet face at x = 0, bend outer wall at x = 0.5 + R + r, outlet
    // face at z = R + 1; the inlet leg's wall gives y, z = -r. Sums of three terms: 1e-15.
    const Aabb box = pipe_bounds(paper_pipe(kCases[0]));
    CHECK(max_abs_diff(box.lo, Vec3(0, -kRadius, -kRadius)) <= 1e-15);
    CHECK(max_abs_diff(box.hi, Vec3(kInletLeg + kBendRadius + kRadius, kRadius,
                                    kBendRadius + kOutletLeg)) <= 1e-15);
  }
  for (int which = 0; which < 5; ++which) {
    const PipeSystem pipe = which < 3 ? paper_pipe(kCases[which]) : general_pipe(which - 3);
    CAPTURE(which);
    const Aabb box = pipe_bounds(pipe);
    std::mt19937_64 rng(23 + which);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    // Random interior points (and wall points) of the finite pipe lie in the box.
    int outside = 0;
    for (int i = 0; i < 20000; ++i) {
      const double rho = i % 2 ? kRadius : kRadius * std::sqrt(u01(rng));
      const Vec3 p = offset_point(pipe, pipe.total_length * u01(rng), rho, rng);
      for (int k = 0; k < 3; ++k)
        if (p[k] < box.lo[k] - 1e-15 || p[k] > box.hi[k] + 1e-15) ++outside;
    }
    CHECK(outside == 0);
    // Tight: dense wall sampling (ds = L/4000, dtheta = 2 pi/128) reaches every face to
    // within the sampling error (about r dtheta^2/8 + R dphi^2/8 < 1e-5 m).
    Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
    for (int i = 0; i <= 4000; ++i) {
      const CentrelineFrame f = centreline_at(pipe, pipe.total_length * i / 4000);
      const Vec3 b1 = (Vec3::UnitX() - f.tangent.x() * f.tangent).norm() > 0.5
                          ? Vec3(Vec3::UnitX() - f.tangent.x() * f.tangent).normalized()
                          : Vec3(Vec3::UnitY() - f.tangent.y() * f.tangent).normalized();
      const Vec3 b2 = f.tangent.cross(b1);
      for (int j = 0; j < 128; ++j) {
        const double th = 2 * kPi * j / 128;
        const Vec3 p = f.point + kRadius * (std::cos(th) * b1 + std::sin(th) * b2);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    CHECK(max_abs_diff(lo, box.lo) <= 1e-5);
    CHECK(max_abs_diff(hi, box.hi) <= 1e-5);
  }
}

TEST_CASE("pipe_wall_query_within gives the full answer (less the arc length) near the wall, the "
          "sign elsewhere") {
  // Same code path as pipe_wall_query, so the comparison is bitwise.
  for (int which = 0; which < 5; ++which) {
    const PipeSystem pipe = which < 3 ? paper_pipe(kCases[which]) : general_pipe(which - 3);
    const double reach = 0.0015; // a particle radius
    int near = 0, far = 0;
    for (const Vec3& p : test_points(pipe, 400 + which)) {
      const PipeWallPoint full = pipe_wall_query(pipe, p);
      PipeWallPoint q;
      const bool hit = pipe_wall_query_within(pipe, p, reach, q);
      CHECK(hit == (std::abs(full.signed_distance) <= reach));
      CHECK(q.signed_distance == full.signed_distance);
      CHECK(q.segment == full.segment);
      if (hit) {
        ++near;
        CHECK(q.closest == full.closest);
        CHECK(q.normal == full.normal);
        CHECK(q.arc_length == 0.0); // not worked out by the contact query
      } else {
        ++far;
      }
    }
    CHECK(near > 10);
    CHECK(far > 10);
  }
}
