// SPDX-License-Identifier: MIT
// The coupling kernel (systems/coupling/): conservation of what is deposited (solids
// volume, momentum), exact interpolation of a uniform field from the usable faces only,
// the wall-law profile inside the first cell off the wall, and bitwise-identical
// depositions at 1 and 2 threads on the parallel path. On the 5 mm cut-cell grid of a
// shortened H-V bend (0.1 m in, 0.2 m out), the paper's geometry at a fraction of the cost.
#include "systems/coupling/deposition.hpp"
#include "systems/coupling/interpolation.hpp"
#include "systems/coupling/kernel.hpp"
#include "systems/gas/gas_grid.hpp"
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <doctest/doctest.h>
#include <limits>
#include <random>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

using namespace elbow;

namespace {

constexpr double kD = 0.05, kNu = 1.8e-5 / 1.225;

PipeSystem short_hv_bend() {
  return build_single_bend_pipe(kD, 0.1, 0.05, 0.2);
}

struct Bend {
  PipeSystem pipe = short_hv_bend();
  FluidGrid grid = build_fluid_grid(pipe, FluidGridOptions{});
};

const Bend& bend() {
  static const Bend b;
  return b;
}

// n particle centres inside the pipe, uniformly over its volume; every third one is moved
// onto the wall so that it touches it (wall distance = its radius).
Vec3Array particles_in_pipe(const PipeSystem& pipe, std::size_t n, double radius,
                            std::uint64_t seed, bool touching = true) {
  const Aabb box = pipe_bounds(pipe);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vec3Array x;
  while (x.size() < n) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = box.lo[a] + u(rng) * (box.hi[a] - box.lo[a]);
    const PipeWallPoint w = pipe_wall_query(pipe, p);
    if (w.signed_distance > -radius || w.arc_length < radius ||
        w.arc_length > pipe.total_length - radius)
      continue;
    if (touching && x.size() % 3 == 0) p = w.closest + radius * w.normal;
    x.push_back(p);
  }
  return x;
}

double particle_volume(double r) {
  return 4.0 / 3.0 * M_PI * r * r * r;
}

} // namespace

TEST_CASE("quadratic B-spline kernel: partition of unity and first moment on the lattice") {
  // sum_k w_k = 1 and sum_k k w_k = s exactly (the kernel reproduces linear fields).
  for (double s : {-3.7, -0.5, 0.0, 0.25, 0.4999999, 0.5, 7.125}) {
    const SplineWeights w = quadratic_bspline(s);
    CHECK(w.w[0] + w.w[1] + w.w[2] == doctest::Approx(1.0).epsilon(1e-15));
    const double m = w.first * w.w[0] + (w.first + 1) * w.w[1] + (w.first + 2) * w.w[2];
    CHECK(m == doctest::Approx(s).epsilon(1e-14));
    CHECK(std::abs(s - (w.first + 1)) <= 0.5); // the middle node is the nearest
  }
}

TEST_CASE("clamp_node_index is std::fmin(std::fmax(v, -1e9), 1e9) for every kind of input") {
  // The inline clamp replaced the two library calls in the kernel and the stencil gather; the
  // interpolated gas state stays bitwise the same only if every input, NaN and the signed
  // zeros included, maps to the same value (compared through the bits).
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double v : {0.0,
                   -0.0,
                   1.0,
                   -1.0,
                   3.5,
                   -2.25,
                   1e9,
                   -1e9,
                   1e9 + 1,
                   -1e9 - 1,
                   2e9,
                   -2e9,
                   std::nextafter(1e9, 0.0),
                   std::nextafter(-1e9, 0.0),
                   1e300,
                   -1e300,
                   inf,
                   -inf,
                   nan,
                   -nan,
                   std::numeric_limits<double>::denorm_min()}) {
    const double want = std::fmin(std::fmax(v, -1e9), 1e9), got = clamp_node_index(v);
    std::uint64_t want_bits, got_bits;
    std::memcpy(&want_bits, &want, sizeof want);
    std::memcpy(&got_bits, &got, sizeof got);
    CHECK_MESSAGE(want_bits == got_bits, "v = ", v);
  }
}

TEST_CASE(
    "deposited solids volume equals the particles' volume, also for particles touching the wall") {
  // sum_c V_c (1 - eps_g,c) = sum_p V_p: the kernel is normalised over the fluid part of the
  // cells it touches, so a particle against the wall (a third of them here) loses nothing
  // to the cells' solid parts. Dilute (no clamps), so exact to round-off: 1e-12.
  const Bend& b = bend();
  const double r = 1.4e-3;
  const Vec3Array x = particles_in_pipe(b.pipe, 1500, r, 3);
  CellStencils st;
  build_cell_stencils(b.grid, x, st);
  CHECK(st.unresolved == 0);
  std::vector<double> eps, radius(x.size(), r);
  const GasFractionReport rep = gas_volume_fraction(b.grid, st, radius, 0.3, eps);
  CHECK(rep.clamped == 0);
  const double h3 = b.grid.h * b.grid.h * b.grid.h;
  double deposited = 0;
  for (std::size_t c = 0; c < b.grid.n_fluid; ++c)
    deposited += b.grid.volume_fraction[c] * h3 * (1.0 - eps[c]);
  const double total = double(x.size()) * particle_volume(r);
  CHECK(deposited == doctest::Approx(total).epsilon(1e-12));
  // One particle touching the wall on its own, against a sharp estimate: its volume is kept.
  Vec3Array one;
  one.push_back(x.get(0)); // slot 0 is a touching one
  build_cell_stencils(b.grid, one, st);
  gas_volume_fraction(b.grid, st, {r}, 0.3, eps);
  deposited = 0;
  for (std::size_t c = 0; c < b.grid.n_fluid; ++c)
    deposited += b.grid.volume_fraction[c] * h3 * (1.0 - eps[c]);
  CHECK(deposited == doctest::Approx(particle_volume(r)).epsilon(1e-12));
  CHECK(-pipe_signed_distance(b.pipe, one.get(0)) == doctest::Approx(r).epsilon(1e-9));
  // Particles off the grid (10 m away, or not finite) deposit nothing and are counted.
  one.push_back(Vec3(10.0, -3.0, 1e12));
  one.push_back(Vec3(std::nan(""), 0.0, 0.0));
  build_cell_stencils(b.grid, one, st);
  CHECK(st.unresolved == 2);
  gas_volume_fraction(b.grid, st, {r, r, r}, 0.3, eps);
  deposited = 0;
  for (std::size_t c = 0; c < b.grid.n_fluid; ++c)
    deposited += b.grid.volume_fraction[c] * h3 * (1.0 - eps[c]);
  CHECK(deposited == doctest::Approx(particle_volume(r)).epsilon(1e-12));
}

TEST_CASE("eps_g is clamped at the floor and each clamp is counted") {
  // 400 particles of 1.4 mm in one spot: far more solids than a cell holds; the cells under
  // the kernel are raised to the floor, and only the clamps break the volume balance.
  const Bend& b = bend();
  Vec3Array x;
  for (int k = 0; k < 400; ++k)
    x.push_back(Vec3(0.05, 0.0, 0.0));
  CellStencils st;
  build_cell_stencils(b.grid, x, st);
  std::vector<double> eps;
  const GasFractionReport rep =
      gas_volume_fraction(b.grid, st, std::vector<double>(400, 1.4e-3), 0.3, eps);
  CHECK(rep.clamped > 0);
  CHECK(rep.min_unclamped < 0.3);
  std::size_t at_floor = 0;
  for (std::size_t c = 0; c < b.grid.n_fluid; ++c) {
    CHECK(eps[c] >= 0.3);
    at_floor += eps[c] == 0.3;
  }
  CHECK(at_floor == rep.clamped);
}

TEST_CASE("deposited momentum: sum_c V_c S_c = sum_p f_p to round-off") {
  // The gas equations carry -S, so the gas receives minus the force on the particles. S
  // accumulates over sub-steps with scale 1/N: after N equal deposits it is their mean.
  const Bend& b = bend();
  const Vec3Array x = particles_in_pipe(b.pipe, 1500, 1.5e-3, 5);
  Vec3Array f;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1e-4, 1e-4);
  Vec3 total = Vec3::Zero();
  for (std::size_t p = 0; p < x.size(); ++p) {
    const Vec3 fp(u(rng) + 2e-4, u(rng), u(rng) - 1e-4);
    f.push_back(fp);
    total += fp;
  }
  CellStencils st;
  build_cell_stencils(b.grid, x, st);
  Vec3Array S;
  S.assign(b.grid.n_cells);
  const int substeps = 4;
  for (int k = 0; k < substeps; ++k)
    deposit_force(st, f, 1.0 / substeps, S);
  const double h3 = b.grid.h * b.grid.h * b.grid.h;
  Vec3 gas = Vec3::Zero();
  for (std::size_t c = 0; c < b.grid.n_cells; ++c)
    gas += b.grid.volume_fraction[c] * h3 * S.get(c);
  // Round-off of ~40,000 terms of similar size: 1e-12 of the sum of magnitudes.
  double scale = 0;
  for (std::size_t p = 0; p < x.size(); ++p)
    scale += f.get(p).norm();
  CHECK((gas - total).norm() < 1e-12 * scale);
}

TEST_CASE("a uniform gas field is interpolated exactly, from usable faces only") {
  // Every usable face holds the uniform value; every other face (closed, or centred in the
  // wall) holds garbage (1e30): interpolation must never read them, and must not count a
  // closed face as zero velocity, so the result is exact right up to the wall. Particles at
  // least a cell from the wall (inside it the wall function applies, tested below).
  const Bend& b = bend();
  const FluidGrid& g = b.grid;
  const Vec3 U(11.9, -0.7, 2.3);
  Vec3Array u;
  u.assign(g.n_cells);
  for (std::size_t c = 0; c < g.n_cells; ++c)
    for (int a = 0; a < 3; ++a)
      (a == 0 ? u.x : a == 1 ? u.y : u.z)[c] = g.usable[a][c] ? U[a] : 1e30;
  const Vec3Array all = particles_in_pipe(b.pipe, 3000, 1.5e-3, 7, false);
  Vec3Array x;
  for (std::size_t p = 0; p < all.size(); ++p)
    if (-pipe_signed_distance(b.pipe, all.get(p)) >= 1.5 * g.h) x.push_back(all.get(p));
  REQUIRE(x.size() > 1000);
  Vec3Array v;
  const InterpolationReport rep = interpolate_gas_velocity(g, b.pipe, u, kNu, x, v);
  CHECK(rep.no_fluid_face == 0);
  CHECK(rep.wall_function == 0);
  double worst = 0;
  for (std::size_t p = 0; p < x.size(); ++p)
    worst = std::max(worst, (v.get(p) - U).norm());
  CHECK(worst < 1e-13 * U.norm());
  // The same for a face field through interpolate_face_field (e.g. the pressure gradient).
  Vec3Array w;
  interpolate_face_field(g, u, x, w);
  CHECK((w.get(0) - U).norm() < 1e-13 * U.norm());
  // Off the grid (far away, or not finite): no face in reach, counted, set to zero.
  Vec3Array lost;
  lost.push_back(Vec3(50.0, 0.0, 0.0));
  lost.push_back(Vec3(0.0, std::nan(""), 0.0));
  CHECK(interpolate_face_field(g, u, lost, w).no_fluid_face == 6);
  CHECK(w.get(1) == Vec3::Zero());
}

TEST_CASE("a linear pressure field gives the exact gradient at the particle") {
  // p = p0 + G . x on the cells: the face gradient (p_c - p_m)/h is G exactly on every usable
  // face, so the interpolated gradient is G anywhere in the pipe.
  const Bend& b = bend();
  const FluidGrid& g = b.grid;
  const Vec3 G(-120.0, 3.0, -12.0);
  std::vector<double> p(g.n_cells);
  for (std::size_t c = 0; c < g.n_cells; ++c) {
    const Vec3 xc = g.origin + g.h * Vec3(g.ci[c] + 0.5, g.cj[c] + 0.5, g.ck[c] + 0.5);
    p[c] = 1000.0 + G.dot(xc);
  }
  Vec3Array grad, at;
  face_pressure_gradient(g, p, grad);
  const Vec3Array x = particles_in_pipe(b.pipe, 500, 1.5e-3, 11);
  const InterpolationReport rep = interpolate_face_field(g, grad, x, at);
  CHECK(rep.no_fluid_face == 0);
  double worst = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    worst = std::max(worst, (at.get(k) - G).norm());
  CHECK(worst < 1e-9 * G.norm()); // differences of ~1e3 Pa over 5 mm: ~1e-11 relative round-off
  // The one-pass form gives the same numbers bit for bit as the two separate calls.
  Vec3Array u, v1, v2, at2;
  u.assign(g.n_cells, 7.0);
  interpolate_gas_velocity(g, b.pipe, u, kNu, x, v1);
  interpolate_gas_state(g, b.pipe, u, grad, kNu, x, v2, at2);
  CHECK(v1.x == v2.x);
  CHECK(v1.z == v2.z);
  CHECK(at.x == at2.x);
  CHECK(at.y == at2.y);
}

TEST_CASE("within 1.5 cells of the wall the gas speed follows the wall law at the particle's "
          "distance, for the u_tau of the resolved velocity 1.5 cells off the wall") {
  // Straight pipe along x, plug flow U on every usable face: the resolved velocity at the
  // reference point (7.5 mm off the wall) is U, so u_tau solves U = u_tau ln(E y_ref
  // u_tau / nu) / kappa (found here by bisection, apart from the engine's Newton). A
  // particle 1.5 mm from the wall (log law) gets u_tau ln(E y+)/kappa along the axis, one at
  // 0.1 mm (y+ ~ 4) the linear law u_tau y+; not zero (a closed face counted as zero would
  // pull it down), not the plug value U. Just inside y_ref it sees ~U: the profile meets
  // the interpolated field.
  std::vector<PipeSegmentSpec> s(1);
  s[0].length = 0.1;
  const PipeSystem pipe = build_pipe(kD, Vec3(0, 0, 0), Vec3(1, 0, 0), s, 0);
  const FluidGrid g = build_fluid_grid(pipe, FluidGridOptions{});
  const double U = 11.9, y_ref = 1.5 * g.h;
  Vec3Array u;
  u.assign(g.n_cells);
  for (std::size_t c = 0; c < g.n_cells; ++c)
    u.x[c] = g.usable[0][c] ? U : 0.0;
  double lo = 0.01, hi = 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid * std::log(9.8 * y_ref * mid / kNu) / 0.41 < U ? lo : hi) = mid;
  }
  const double ut = 0.5 * (lo + hi);
  struct Case {
    double y;
    double expected;
    double tolerance;
  };
  const Case cases[] = {{1.5e-3, ut * std::log(9.8 * 1.5e-3 * ut / kNu) / 0.41, 1e-10},
                        {0.1e-3, ut * ut * 0.1e-3 / kNu, 1e-10},
                        {y_ref * (1 - 1e-9), U, 1e-8}};
  for (const Case& c : cases)
    for (double angle : {0.3, 1.9, 4.0}) { // around the circumference: cut cells of all shapes
      Vec3Array x;
      x.push_back(Vec3(0.05, (0.025 - c.y) * std::cos(angle), (0.025 - c.y) * std::sin(angle)));
      Vec3Array v;
      const InterpolationReport rep = interpolate_gas_velocity(g, pipe, u, kNu, x, v);
      CHECK(rep.wall_function == 1);
      CHECK(v.x[0] == doctest::Approx(c.expected).epsilon(c.tolerance));
      CHECK(std::abs(v.y[0]) + std::abs(v.z[0]) < 1e-12 * U);
    }
  CHECK(cases[0].expected > 0.7 * U); // the log law near the wall: ~0.8 of the bulk
  CHECK(cases[0].expected < 0.9 * U);
}

TEST_CASE("depositions are bitwise identical at 1 and 2 threads on the parallel path") {
  // 20,000 particles with the parallel threshold lowered to 1: the stencil build and the
  // slab-group deposition run as TBB loops. The 2-thread run must really have used two
  // threads; the serial path (default threshold) must agree bit for bit too.
  const Bend& b = bend();
  const Vec3Array x = particles_in_pipe(b.pipe, 20000, 1.4e-3, 13);
  Vec3Array f;
  for (std::size_t p = 0; p < x.size(); ++p)
    f.push_back(Vec3(1e-4 * std::sin(double(p)), 3e-5, -2e-5 * std::cos(0.3 * p)));
  const std::vector<double> radius(x.size(), 1.4e-3);
  struct Result {
    std::vector<double> eps;
    Vec3Array S;
    std::size_t threads = 0, groups = 0;
  };
  auto run = [&](std::size_t serial_below) {
    Result r;
    CellStencils st;
    st.serial_below = serial_below;
    build_cell_stencils(b.grid, x, st);
    r.S.assign(b.grid.n_cells);
    for (int k = 0; k < 3; ++k) {
      const DepositionReport d = deposit_force(st, f, 1.0 / 3.0, r.S);
      r.threads = std::max(r.threads, d.threads);
      r.groups = std::max(r.groups, d.concurrent_groups);
    }
    gas_volume_fraction(b.grid, st, radius, 0.3, r.eps);
    return r;
  };
  Result one, two;
  tbb::task_arena(1).execute([&] { one = run(1); });
  // On a loaded machine the second worker may sleep through a short loop: wake it first
  // (two tasks that wait for each other, up to 20 ms) and retry a few times.
  tbb::task_arena arena(2);
  for (int attempt = 0; attempt < 10 && two.threads < 2; ++attempt)
    arena.execute([&] {
      std::atomic<int> arrived{0};
      tbb::parallel_for(0, 2, [&](int) {
        arrived.fetch_add(1);
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
        while (arrived.load() < 2 && std::chrono::steady_clock::now() < until) {
        }
      });
      two = run(1);
    });
  const Result serial = run(8192 * 8);
  CHECK(one.groups > 2);
  CHECK(one.threads == 1);
  CHECK(two.threads == 2);
  CHECK(serial.groups == 0); // really the serial path
  CHECK(one.S.x == two.S.x);
  CHECK(one.S.y == two.S.y);
  CHECK(one.S.z == two.S.z);
  CHECK(one.eps == two.eps);
  CHECK(serial.S.x == two.S.x);
  CHECK(serial.eps == two.eps);
}
