// SPDX-License-Identifier: MIT
// Gas-step benchmark: the default H-V bend (D = 0.05 m, 0.5 m inlet leg along +x, 90 degree
// bend R = 0.05 m turning to +z, 1.0 m outlet leg) on 5 mm cells, 16 m/s, dt = 5e-4 s,
// running the same gas stage as `elbow run` (engine/core/gas_stage.cpp). After a warm-up (the
// start-up transient needs many more Poisson iterations than the running flow), N steps
// are timed at 1 and at 2 threads from the same state, the two runs checked bitwise
// identical, and the per-system cost printed from the stage's profiler.
//
//   bench_gas [--turbulence mixing_length|k_epsilon] [steps = 100] [warmup_steps = 300]
// (bench_gas 100 2000 also shows the 1 s stability run at the paper's CFL on the full grid)
//
// Size mode (bench/growth.py): the cell size scaled by F^(-1/3), so the fluid cells grow
// ~F times; dt stays 5e-4 s (the scene's step), or scales with the cell (--constant-cfl).
// Warm-up at 2 threads, then the steps at 1 and 2 threads from the same state; one JSON
// line on stdout.
//   bench_gas --cells-factor F [--constant-cfl] [steps = 100] [warmup_steps = 300]
#include "components/pipe_geometry.hpp"
#include "engine/core/gas_stage.hpp"
#include "systems/gas/gas_sampling.hpp"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

using namespace elbow;

namespace {

struct Totals {
  double cpu = 0, wall = 0; // process CPU time (all threads) and wall time, s
  long iterations = 0, passes = 0, diffusive = 0;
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
    t.passes += r.convective_passes;
    t.diffusive += r.diffusive_substeps;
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

// Runs f with T threads: inside an arena of T under a global_control of T (a bare
// global_control leaks the static partitioner's proxy tasks: oneTBB #1403, engine/app/main.cpp).
template <class F>
void with_threads(int threads, F&& f) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  tbb::task_arena arena(threads);
  arena.execute(f);
}

nlohmann::json to_json(const Totals& t, int steps, std::size_t cells) {
  nlohmann::json systems = nlohmann::json::array();
  std::vector<ProfileEntry> sorted = t.systems;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.seconds > b.seconds; });
  for (const ProfileEntry& e : sorted)
    systems.push_back({{"system", e.name},
                       {"us_per_cell_step", 1e6 * e.seconds / (double(steps) * cells)},
                       {"share", e.seconds / t.wall}});
  return {{"seconds", t.wall},
          {"ms_per_step", 1e3 * t.wall / steps},
          {"us_per_cell_step", 1e6 * t.wall / (double(steps) * cells)},
          {"cores_used", t.cpu / t.wall},
          {"poisson_iterations_per_step", double(t.iterations) / steps},
          {"convective_passes_per_step", double(t.passes) / steps},
          {"diffusive_substeps_per_step", double(t.diffusive) / steps},
          {"max_cfl", t.max_cfl},
          {"worst_mass_imbalance", t.worst_mass},
          {"profile", systems}};
}

// --cells-factor F: one JSON line (fields above), 1 and 2 threads.
int run_factor(double factor, bool constant_cfl, TurbulenceModel turbulence, int steps,
               int warmup) {
  const PipeSystem pipe = build_single_bend_pipe(0.05, 0.5, 0.05, 1.0);
  GasSolverSettings s;
  s.turbulence = turbulence;
  s.inlet_velocity = 16.0;
  s.dt = 5e-4;
  s.cell_size = 0.005 / std::cbrt(factor);
  if (constant_cfl) s.dt /= std::cbrt(factor);
  std::optional<GasRig> rig; // built and warmed up at 2 threads
  double build_s = 0;
  Totals w;
  with_threads(2, [&] {
    const auto tb = std::chrono::steady_clock::now();
    rig.emplace(pipe, s);
    build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
    w = run(*rig, warmup, false);
  });
  const std::size_t cells = rig->grid().n_fluid;
  // One copy of the warm state, so that both thread counts start from it on one rig.
  const World start = rig->world();
  Totals t1, t2;
  with_threads(1, [&] { t1 = run(*rig, steps, false); });
  const GasVelocity u1 = rig->velocity();
  const GasPressure p1 = rig->pressure();
  rig->world() = start;
  with_threads(2, [&] { t2 = run(*rig, steps, false); });
  const std::size_t bytes = p1.p.size() * sizeof(double);
  const Vec3Array& u2 = rig->velocity().u;
  const bool same = std::memcmp(u1.u.x.data(), u2.x.data(), bytes) == 0 &&
                    std::memcmp(u1.u.y.data(), u2.y.data(), bytes) == 0 &&
                    std::memcmp(u1.u.z.data(), u2.z.data(), bytes) == 0 &&
                    std::memcmp(p1.p.data(), rig->pressure().p.data(), bytes) == 0;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const nlohmann::json out = {
      {"mode", "gas"},
      {"cells_factor", factor},
      {"constant_cfl", constant_cfl},
      {"turbulence", to_string(s.turbulence)},
      {"cell_size_m", s.cell_size},
      {"dt_s", s.dt},
      {"fluid_cells", cells},
      {"ghost_cells", rig->grid().n_cells - cells},
      {"multigrid_levels", rig->world().get<PressureSolverState>().levels.size()},
      {"grid_build_seconds", build_s},
      {"steps", steps},
      {"warmup_steps", warmup},
      {"warmup_seconds", w.wall},
      {"warmup_poisson_iterations_per_step", double(w.iterations) / std::max(warmup, 1)},
      {"poisson_iterations_per_step", double(t1.iterations) / steps},
      {"us_per_cell_step_1", 1e6 * t1.wall / (double(steps) * cells)},
      {"us_per_cell_step_2", 1e6 * t2.wall / (double(steps) * cells)},
      {"speedup_2_threads", t1.wall / t2.wall},
      {"bitwise_identical", same},
      {"max_rss_mib", double(usage.ru_maxrss) / 1024.0},
      {"threads_1", to_json(t1, steps, cells)},
      {"threads_2", to_json(t2, steps, cells)}};
  std::printf("%s\n", out.dump().c_str());
  return same ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
  // --cells-factor F [--constant-cfl] anywhere; the rest positional as before
  double factor = 0;
  bool constant_cfl = false;
  TurbulenceModel turbulence = TurbulenceModel::mixing_length;
  std::vector<const char*> positional;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--cells-factor" && a + 1 < argc)
      factor = std::atof(argv[++a]);
    else if (arg == "--constant-cfl")
      constant_cfl = true;
    else if (arg == "--turbulence" && a + 1 < argc && turbulence_model_from_string(argv[a + 1]))
      turbulence = *turbulence_model_from_string(argv[++a]);
    else if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr,
                   "bench_gas: unknown or incomplete option %s\n"
                   "usage: bench_gas [--turbulence mixing_length|k_epsilon|laminar] "
                   "[steps] [warmup_steps]\n"
                   "       bench_gas --cells-factor F [--constant-cfl] [--turbulence M] "
                   "[steps] [warmup_steps]\n",
                   arg.c_str());
      return 2;
    } else
      positional.push_back(argv[a]);
  }
  const int steps = positional.size() > 0 ? std::atoi(positional[0]) : 100;
  const int warmup = positional.size() > 1 ? std::atoi(positional[1]) : 300;
  if (factor > 0) return run_factor(factor, constant_cfl, turbulence, std::max(steps, 1), warmup);
  const PipeSystem pipe = build_single_bend_pipe(0.05, 0.5, 0.05, 1.0);
  GasSolverSettings s;
  s.turbulence = turbulence;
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
  with_threads(2, [&] {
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
  });
  // identical starting states for both thread counts (the stage is bound to each rig's
  // world, so the state is copied in)
  GasRig r1(pipe, s), r2(pipe, s);
  r1.world() = warm.world();
  r2.world() = warm.world();
  Totals t1, t2;
  with_threads(1, [&] { t1 = run(r1, steps, false); });
  with_threads(2, [&] { t2 = run(r2, steps, false); });
  print("1 thread", t1, steps, g.n_fluid);
  print("2 threads", t2, steps, g.n_fluid);
  const bool same = same_fields(r1, r2);
  with_threads(1, [&] {
    // the traditional model (eps_g field, re-assembled Poisson weights every step) from the
    // same state, 1 thread, eps_g = 1 (its cost does not depend on the values)
    GasSolverSettings st = s;
    st.model = GasModel::traditional;
    GasRig r3(pipe, st);
    r3.world() = warm.world();
    r3.settings() = st;
    const Totals t3 = run(r3, steps, false);
    print("1 thread, traditional model", t3, steps, g.n_fluid);
  });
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
