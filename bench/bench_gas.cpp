// SPDX-License-Identifier: MIT
// Gas-step benchmark: the default H-V bend (D = 0.05 m, 0.5 m inlet leg along +x, 90 degree
// bend R = 0.05 m turning to +z, 1.0 m outlet leg) on 5 mm cells, 16 m/s, dt = 5e-4 s,
// running the same gas stage as `elbow run` (engine/gas_stage.cpp). After a warm-up (the
// start-up transient needs many more Poisson iterations than the running flow), N steps
// are timed at 1 and at 2 threads from the same state, the two runs checked bitwise
// identical, and the per-system cost printed from the stage's profiler.
//
//   bench_gas [steps = 100] [warmup_steps = 300]
// (bench_gas 100 2000 also shows the 1 s stability run at the paper's CFL on the full grid)
#include "components/pipe_geometry.hpp"
#include "engine/gas_stage.hpp"
#include "systems/gas/gas_sampling.hpp"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <tbb/global_control.h>

using namespace elbow;

namespace {

struct Totals {
  double cpu = 0, wall = 0; // process CPU time (all threads) and wall time, s
  long iterations = 0;
  double max_cfl = 0, worst_mass = 0, worst_residual = 0;
  int max_passes = 0;
  std::vector<ProfileEntry> systems; // per-system time of these steps
};

Totals run(GasRig& rig, int steps, bool graph) {
  Totals t;
  const std::vector<ProfileEntry> before = rig.profiler().entries();
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < steps; ++n) {
    const GasStepReport& r = rig.step(graph);
    t.iterations += r.poisson_iterations;
    t.max_cfl = std::max(t.max_cfl, r.max_cfl);
    t.max_passes = std::max(t.max_passes, r.convective_passes);
    t.worst_mass = std::max(t.worst_mass, std::abs(r.outlet_flux - r.inlet_flux) / r.inlet_flux);
    t.worst_residual = std::max(t.worst_residual, r.poisson_residual);
  }
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  t.systems = rig.profiler().entries();
  for (std::size_t k = 0; k < t.systems.size(); ++k)
    if (k < before.size()) t.systems[k].seconds -= before[k].seconds;
  return t;
}

void print(const char* label, const Totals& t, int steps, std::size_t cells) {
  const double ms = 1e3 * t.wall / steps;
  std::printf("%s: %8.2f ms/step  %6.3f us/cell-step  Poisson it %.2f/step  (max CFL %.2f, "
              "convective sweeps %d, worst |dQ|/Q %.1e, worst residual %.1e)\n",
              label, ms, 1e6 * t.wall / (double(steps) * cells), double(t.iterations) / steps,
              t.max_cfl, t.max_passes, t.worst_mass, t.worst_residual);
  for (const ProfileEntry& e : t.systems)
    std::printf("    %-28s %8.3f ms/step  %6.3f us/cell  %5.1f %%\n", e.name.c_str(),
                1e3 * e.seconds / steps, 1e6 * e.seconds / (double(steps) * cells),
                100 * e.seconds / t.wall);
}

bool same_fields(const GasRig& a, const GasRig& b) {
  const std::size_t bytes = a.pressure().p.size() * sizeof(double);
  const Vec3Array &ua = a.velocity().u, &ub = b.velocity().u;
  return std::memcmp(ua.x.data(), ub.x.data(), bytes) == 0 &&
         std::memcmp(ua.y.data(), ub.y.data(), bytes) == 0 &&
         std::memcmp(ua.z.data(), ub.z.data(), bytes) == 0 &&
         std::memcmp(a.pressure().p.data(), b.pressure().p.data(), bytes) == 0;
}

} // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 100;
  const int warmup = argc > 2 ? std::atoi(argv[2]) : 300;
  const PipeSystem pipe = build_single_bend_pipe(0.05, 0.5, 0.05, 1.0);
  GasSolverSettings s;
  s.inlet_velocity = 16.0;
  s.dt = 5e-4;
  s.cell_size = 0.005;
  const auto tb = std::chrono::steady_clock::now();
  GasRig warm(pipe, s);
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
  const FluidGrid& g = warm.grid();
  std::printf("H-V bend, 5 mm cells: %zu fluid cells (+%zu ghost), %zu multigrid levels, "
              "grid build %.2f s\n",
              g.n_fluid, g.n_cells - g.n_fluid,
              warm.world().get<PressureSolverState>().levels.size(), build_s);
  std::printf("16 m/s, dt %.1e s, model %s, turbulence %s, tolerance %.0e\n", s.dt,
              to_string(s.model).c_str(), to_string(s.turbulence).c_str(), s.tolerance);
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    const Totals w = run(warm, warmup, false);
    double umax = 0;
    const Vec3Array& u = warm.velocity().u;
    for (std::size_t q = 0; q < g.n_cells; ++q)
      umax = std::max({umax, std::abs(u.x[q]), std::abs(u.y[q]), std::abs(u.z[q])});
    std::printf("warm-up: %d steps (%.3f s simulated), %.2f Poisson it/step, max CFL %.2f, "
                "worst |dQ|/Q %.1e, worst residual %.1e, final |u|max %.1f m/s, pressure "
                "drop %.1f Pa\n",
                warmup, warmup * s.dt, double(w.iterations) / std::max(warmup, 1), w.max_cfl,
                w.worst_mass, w.worst_residual, umax, gas_inlet_pressure(g, warm.pressure()));
  }
  // identical starting states for both thread counts (the stage is bound to each rig's
  // world, so the state is copied in)
  GasRig r1(pipe, s), r2(pipe, s);
  r1.world() = warm.world();
  r2.world() = warm.world();
  Totals t1, t2;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    t1 = run(r1, steps, false);
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    t2 = run(r2, steps, false);
  }
  print("1 thread", t1, steps, g.n_fluid);
  print("2 threads", t2, steps, g.n_fluid);
  const bool same = same_fields(r1, r2);
  {
    // the traditional model (eps_g field, re-assembled Poisson weights every step) from the
    // same state, 1 thread, eps_g = 1 (its cost does not depend on the values)
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    GasSolverSettings st = s;
    st.model = GasModel::traditional;
    GasRig r3(pipe, st);
    r3.world() = warm.world();
    r3.settings() = st;
    const Totals t3 = run(r3, steps, false);
    print("1 thread, traditional model", t3, steps, g.n_fluid);
  }
  // On a shared machine the second thread may not get a core: CPU time / wall time shows
  // how many cores the 2-thread run really had.
  std::printf("cores actually used (process CPU time / wall time): 1 thread %.2f, 2 threads "
              "%.2f\n",
              t1.cpu / t1.wall, t2.cpu / t2.wall);
  std::printf("2-thread speedup %.2fx; 1- and 2-thread fields bitwise identical: %s\n",
              t1.wall / t2.wall, same ? "yes" : "NO");
  const double us = 1e6 * t1.wall / (double(steps) * g.n_fluid);
  std::printf("target: <= 0.45 us per fluid cell per gas step on one core (%s), 2 threads >= "
              "1.6x (%s)\n",
              us <= 0.45 ? "met" : "NOT met", t1.wall / t2.wall >= 1.6 ? "met" : "NOT met");
  return same ? 0 : 1;
}
