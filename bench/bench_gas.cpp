// SPDX-License-Identifier: MIT
// Gas-step benchmark (issue 4, "Done when" 3): the default H-V bend (D = 0.05 m, 0.5 m
// inlet leg along +x, 90 degree bend R = 0.05 m turning to +z, 1.0 m outlet leg) on 5 mm
// cells, 16 m/s, dt = 5e-4 s. After a warm-up (the start-up transient needs many more
// Poisson iterations than the running flow), N steps are timed at 1 and at 2 threads
// from the same state; the two runs are also checked to be bitwise identical.
//
//   bench_gas [steps = 100] [warmup_steps = 300]
// (bench_gas 100 2000 also shows the 1 s stability run at the paper's CFL on the full grid)
#include "components/pipe_geometry.hpp"
#include "systems/gas/gas_solver.hpp"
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
  double cpu = 0; // process CPU time (all threads), s
  double wall = 0, boundary = 0, turbulence = 0, predictor = 0, pressure = 0, correction = 0;
  long iterations = 0;
  double max_cfl = 0, worst_mass = 0, worst_residual = 0;
  int max_passes = 0;
};

Totals run(const FluidGrid& g, const GasSolverSettings& s, FluidCells& c, GasWorkspace& w,
           PressureSolverState& p, int steps) {
  Totals t;
  const std::clock_t c0 = std::clock();
  for (int n = 0; n < steps; ++n) {
    const auto t0 = std::chrono::steady_clock::now();
    const GasStepReport r = gas_step(g, s, c, w, p);
    t.wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t.boundary += r.t_boundary;
    t.turbulence += r.t_turbulence;
    t.predictor += r.t_predictor;
    t.pressure += r.t_pressure;
    t.correction += r.t_correction;
    t.iterations += r.poisson_iterations;
    t.max_cfl = std::max(t.max_cfl, r.max_cfl);
    t.max_passes = std::max(t.max_passes, r.convective_passes);
    t.worst_mass = std::max(t.worst_mass, std::abs(r.outlet_flux - r.inlet_flux) / r.inlet_flux);
    t.worst_residual = std::max(t.worst_residual, r.poisson_residual);
  }
  t.cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  return t;
}

void print(const char* label, const Totals& t, int steps, std::size_t cells) {
  const double ms = 1e3 * t.wall / steps;
  std::printf("%s: %8.2f ms/step  %6.3f us/cell-step  Poisson it %.2f/step  (max CFL %.2f, "
              "convective sweeps %d, worst |dQ|/Q %.1e, worst residual %.1e)\n",
              label, ms, 1e6 * t.wall / (double(steps) * cells), double(t.iterations) / steps,
              t.max_cfl, t.max_passes, t.worst_mass, t.worst_residual);
  auto row = [&](const char* name, double s) {
    std::printf("    %-28s %8.3f ms/step  %6.3f us/cell  %5.1f %%\n", name, 1e3 * s / steps,
                1e6 * s / (double(steps) * cells), 100 * s / t.wall);
  };
  row("gas_boundary_conditions+flux", t.boundary);
  row("gas_turbulence", t.turbulence);
  row("gas_momentum_predictor", t.predictor);
  row("gas_pressure_solve", t.pressure);
  row("gas_velocity_correction", t.correction);
}

} // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 100;
  const int warmup = argc > 2 ? std::atoi(argv[2]) : 300;
  std::vector<PipeSegmentSpec> pieces(3);
  pieces[0].kind = PipeSegmentSpec::Kind::straight;
  pieces[0].length = 0.5;
  pieces[1].kind = PipeSegmentSpec::Kind::bend;
  pieces[1].bend_radius = 0.05;
  pieces[1].angle = M_PI / 2;
  pieces[1].turn = Vec3(0, 0, 1);
  pieces[2].kind = PipeSegmentSpec::Kind::straight;
  pieces[2].length = 1.0;
  const PipeSystem pipe = build_pipe(0.05, Vec3(0, 0, 0), Vec3(1, 0, 0), pieces, 0);
  GasSolverSettings s;
  s.inlet_velocity = 16.0;
  s.dt = 5e-4;
  s.cell_size = 0.005;
  const auto tb = std::chrono::steady_clock::now();
  GasPhase gas = make_gas_phase(pipe, s);
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
  const FluidGrid& g = gas.grid;
  std::printf("H-V bend, 5 mm cells: %zu fluid cells (+%zu ghost), %zu multigrid levels, "
              "grid build %.2f s\n",
              g.n_fluid, g.n_cells - g.n_fluid, gas.pressure.levels.size(), build_s);
  std::printf("16 m/s, dt %.1e s, model %s, turbulence %s, tolerance %.0e\n", s.dt,
              to_string(s.model).c_str(), to_string(s.turbulence).c_str(), s.tolerance);
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    const Totals w = run(g, s, gas.cells, gas.work, gas.pressure, warmup);
    double umax = 0;
    for (std::size_t q = 0; q < g.n_cells; ++q)
      umax = std::max({umax, std::abs(gas.cells.u.x[q]), std::abs(gas.cells.u.y[q]),
                       std::abs(gas.cells.u.z[q])});
    std::printf("warm-up: %d steps (%.3f s simulated), %.2f Poisson it/step, max CFL %.2f, "
                "worst |dQ|/Q %.1e, worst residual %.1e, final |u|max %.1f m/s, pressure "
                "drop %.1f Pa\n",
                warmup, warmup * s.dt, double(w.iterations) / std::max(warmup, 1), w.max_cfl,
                w.worst_mass, w.worst_residual, umax, gas_inlet_pressure(g, gas.cells));
  }
  // identical starting states for both thread counts
  FluidCells c1 = gas.cells, c2 = gas.cells;
  GasWorkspace w1 = gas.work, w2 = gas.work;
  PressureSolverState p1 = gas.pressure, p2 = gas.pressure;
  Totals t1, t2;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    t1 = run(g, s, c1, w1, p1, steps);
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    t2 = run(g, s, c2, w2, p2, steps);
  }
  print("1 thread", t1, steps, g.n_fluid);
  print("2 threads", t2, steps, g.n_fluid);
  const bool same = std::memcmp(c1.u.x.data(), c2.u.x.data(), c1.u.x.size() * 8) == 0 &&
                    std::memcmp(c1.u.z.data(), c2.u.z.data(), c1.u.z.size() * 8) == 0 &&
                    std::memcmp(c1.p.data(), c2.p.data(), c1.p.size() * 8) == 0;
  {
    // the traditional model (eps_g field, re-assembled Poisson weights every step) from the
    // same state, 1 thread, eps_g = 1 (its cost does not depend on the values)
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    GasSolverSettings st = s;
    st.model = GasModel::traditional;
    FluidCells c3 = gas.cells;
    GasWorkspace w3 = gas.work;
    PressureSolverState p3 = gas.pressure;
    const Totals t3 = run(g, st, c3, w3, p3, steps);
    print("1 thread, traditional model", t3, steps, g.n_fluid);
  }
  // On a shared machine the second thread may not get a core: CPU time / wall time shows
  // how many cores the 2-thread run really had.
  std::printf("cores actually used (process CPU time / wall time): 1 thread %.2f, 2 threads "
              "%.2f\n",
              t1.cpu / t1.wall, t2.cpu / t2.wall);
  std::printf("2-thread speedup %.2fx; 1- and 2-thread fields bitwise identical: %s\n",
              t1.wall / t2.wall, same ? "yes" : "NO");
  std::printf("target: <= 1.3 us per fluid cell per gas step on one core (%s), 2 threads >= "
              "1.6x (%s)\n",
              1e6 * t1.wall / (double(steps) * g.n_fluid) <= 1.3 ? "met" : "NOT met",
              t1.wall / t2.wall >= 1.6 ? "met" : "NOT met");
  return same ? 0 : 1;
}
