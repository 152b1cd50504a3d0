// SPDX-License-Identifier: MIT
// Coupling-kernel benchmark (systems/coupling/): the cost of each kernel per call and per
// particle for the paper's load, ~1,500 particles in the 5 mm H-V grid (0.5 m in, R = D,
// 1.0 m out), a third of them against the wall as in a rope. Best of `rounds` rounds of
// `calls` calls each, in thread CPU time (the machine is shared; see README.md). Serial
// (below the parallel threshold).
// usage: bench_coupling [particles] [calls] [rounds]
#include "systems/coupling/deposition.hpp"
#include "systems/coupling/drag.hpp"
#include "systems/coupling/interpolation.hpp"
#include "systems/gas/gas_grid.hpp"
#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <fmt/format.h>
#include <functional>
#include <random>

using namespace elbow;

namespace {

PipeSystem hv_bend() {
  return build_single_bend_pipe(0.05, 0.5, 0.05, 1.0);
}

Vec3Array particles(const PipeSystem& pipe, std::size_t n, double r) {
  const Aabb box = pipe_bounds(pipe);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vec3Array x;
  while (x.size() < n) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = box.lo[a] + u(rng) * (box.hi[a] - box.lo[a]);
    const PipeWallPoint w = pipe_wall_query(pipe, p);
    if (w.signed_distance > -r || w.arc_length < r || w.arc_length > pipe.total_length - r)
      continue;
    if (x.size() % 3 == 0) p = w.closest + (r + 1e-4) * w.normal;
    x.push_back(p);
  }
  // Slots in spatial order, as the DEM's Morton reorder keeps them: here by arc length.
  std::vector<std::pair<double, std::size_t>> key(n);
  for (std::size_t k = 0; k < n; ++k)
    key[k] = {pipe_wall_query(pipe, x.get(k)).arc_length, k};
  std::sort(key.begin(), key.end());
  Vec3Array sorted;
  for (const auto& [s, k] : key)
    sorted.push_back(x.get(k));
  return sorted;
}

// CPU time of this thread (the loops are serial): less disturbed by other load on the
// shared machine than wall time.
double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double best_us(int calls, int rounds, const std::function<void()>& f) {
  double best = 1e300;
  for (int r = 0; r < rounds; ++r) {
    const double t0 = thread_seconds();
    for (int k = 0; k < calls; ++k)
      f();
    best = std::min(best, thread_seconds() - t0);
  }
  return 1e6 * best / calls;
}

} // namespace

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::size_t(std::atol(argv[1])) : 1500;
  const int calls = argc > 2 ? std::atoi(argv[2]) : 2000;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 5;
  const PipeSystem pipe = hv_bend();
  const FluidGrid grid = build_fluid_grid(pipe, FluidGridOptions{});
  // A plug flow of 11.9 m/s along each leg's axis is enough for the cost: the usable
  // faces carry it, the pressure falls linearly along x.
  Vec3Array u;
  u.assign(grid.n_cells);
  std::vector<double> p(grid.n_cells);
  for (std::size_t c = 0; c < grid.n_cells; ++c) {
    u.x[c] = grid.usable[0][c] ? 11.9 : 0.0;
    u.z[c] = grid.usable[2][c] ? 0.5 : 0.0;
    p[c] = -100.0 * grid.ci[c] * grid.h;
  }
  const Vec3Array x = particles(pipe, n, 1.4e-3);
  const std::vector<double> radius(n, 1.4e-3);
  Vec3Array f, v, grad, at;
  f.assign(n, 1e-4);
  CellStencils st;
  build_cell_stencils(grid, x, st);
  Vec3Array S;
  S.assign(grid.n_cells);
  std::vector<double> eps;
  face_pressure_gradient(grid, p, grad);
  const double nu = 1.8e-5 / 1.225;
  fmt::print("{} particles, {} gas cells (5 mm H-V grid), best of {} rounds x {} calls\n", n,
             grid.n_cells, rounds, calls);
  fmt::print("{:<34} {:>12} {:>16}\n", "kernel", "us per call", "ns per particle");
  auto row = [&](const char* name, double us) {
    fmt::print("{:<34} {:>12.2f} {:>16.1f}\n", name, us, 1e3 * us / double(n));
  };
  row("build_cell_stencils", best_us(calls, rounds, [&] { build_cell_stencils(grid, x, st); }));
  row("deposit_force", best_us(calls, rounds, [&] { deposit_force(st, f, 0.01, S); }));
  row("interpolate_gas_velocity",
      best_us(calls, rounds, [&] { interpolate_gas_velocity(grid, pipe, u, nu, x, v); }));
  row("drag_force (Schiller-Naumann)", best_us(calls, rounds, [&] {
        for (std::size_t p = 0; p < n; ++p)
          f.set(p, drag_force(DragLaw::schiller_naumann, GasProperties{}, 2.8e-3, 1.0, v.get(p)));
      }));
  row("interpolate_gas_state (u and grad p)",
      best_us(calls, rounds, [&] { interpolate_gas_state(grid, pipe, u, grad, nu, x, v, at); }));
  row("interpolate_face_field (grad p)",
      best_us(calls, rounds, [&] { interpolate_face_field(grid, grad, x, at); }));
  const int per_gas_step = std::max(1, calls / 20);
  row("gas_volume_fraction (per gas step)",
      best_us(per_gas_step, rounds, [&] { gas_volume_fraction(grid, st, radius, 0.3, eps); }));
  row("face_pressure_gradient (per gas step)",
      best_us(per_gas_step, rounds, [&] { face_pressure_gradient(grid, p, grad); }));
  return 0;
}
