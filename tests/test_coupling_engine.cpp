// SPDX-License-Identifier: MIT
// The coupling as the engine runs it (systems/coupling/coupling_systems.hpp, docs/coupling.md):
// drag against closed-form and ODE results, exact momentum bookkeeping, conserved solids
// volume, the traditional model reducing to the simplified one without particles, and
// bitwise-identical results on 1 and 2 threads on the parallel paths.
#include "engine/core/gas_stage.hpp"
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "support.hpp"
#include "systems/coupling/coupling_systems.hpp"
#include "systems/coupling/drag.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <numbers>
#include <tbb/global_control.h>

using namespace elbow;

namespace {

RunResult run_quietly(Simulation& sim) {
  RunOptions options;
  options.progress = false;
  return run(sim, options);
}

double sphere_volume(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

} // namespace

TEST_CASE("a 3 mm sphere falling through still air reaches the drag law's terminal velocity") {
  // Schiller-Naumann above Re = 1000 is C_D = 0.44, so the terminal velocity is closed form:
  // (m - rho_g V) g = 1/2 C_D rho_g A v^2  ->  v_t = sqrt(4 d g (rho_p - rho_g) / (3 C_D rho_g)),
  // and Re(v_t) = 1846 > 1000 confirms the branch. The buoyancy comes from f_B = -V grad p
  // of the hydrostatic gas. 3.5 s of fall (26 m) is 3.8 v_t / g: the constant-C_D solution
  // v_t tanh(g t / v_t) is within 0.1 % there; the slower start below Re = 1000 costs
  // well under that. Tolerance 1 % (the issue's), measured ~0.1 %.
  const double d = 0.003, rho_p = 1123.0, rho_g = 1.225, g = 9.81, mu = 1.8e-5;
  const double v_t = std::sqrt(4.0 * d * g * (rho_p - rho_g) / (3.0 * 0.44 * rho_g));
  REQUIRE(rho_g * d * v_t / mu > 1000.0);
  Simulation sim(test::scene("tests/scenes/fall_column.toml"));
  const RunResult result = run_quietly(sim);
  REQUIRE(result.completed);
  const Vec3 v = sim.world().get<ParticleState>().velocity.get(0);
  MESSAGE("terminal velocity: closed form ", v_t, " m/s, engine ", -v.z(), " m/s");
  CHECK(std::abs(-v.z() - v_t) < 0.01 * v_t);
  CHECK(std::hypot(v.x(), v.y()) < 1e-6 * v_t); // straight down the axis
  // the air stays nearly still: the particle only stirs it locally
  double u_max = 0;
  const GasVelocity& gas = sim.world().get<GasVelocity>();
  for (std::size_t c = 0; c < gas.u.size(); ++c)
    u_max = std::max(u_max, gas.u.get(c).norm());
  CHECK(u_max < 0.05 * v_t);
}

TEST_CASE("a particle at rest in a uniform stream accelerates as the drag law predicts") {
  // The gas field is set to a uniform 10 m/s along the pipe and frozen; the DEM steps alone
  // run on it. Reference: dv/dt = beta(|U - v|) (U - v) / m with Schiller-Naumann, by RK4
  // with 5e-7 s steps. The engine's velocity Verlet starts with no gas force in its first
  // half kick, so its v(t) is the ODE's v(t - dt/2); it holds the gas state for 10
  // sub-steps (exact here: the field is uniform). Tolerance 1e-3 relative (the kick's
  // O(dt^2) error is ~1e-6).
  Simulation sim(test::scene("tests/scenes/uniform_stream.toml"));
  World& w = sim.world();
  const double U = 10.0;
  GasVelocity& gas = w.get<GasVelocity>();
  std::fill(gas.u.x.begin(), gas.u.x.end(), U);
  std::fill(gas.u.y.begin(), gas.u.y.end(), 0.0);
  std::fill(gas.u.z.begin(), gas.u.z.end(), 0.0);
  std::fill(w.get<GasPressure>().p.begin(), w.get<GasPressure>().p.end(), 0.0);
  coupling_freeze_gas_field(w.get<FluidGrid>(), w.get<GasClock>(), w.get<GasSolverSettings>(), gas,
                            w.get<GasCellVelocity>(), w.get<GasPressure>(),
                            w.get<GasVolumeFraction>(), w.get<FrozenGasField>());
  const double r = 0.0014, m = 1123.0 * sphere_volume(r);
  const GasProperties air{1.225, 1.8e-5};
  auto accel = [&](double v) {
    return drag_coefficient(DragLaw::schiller_naumann, air, 2 * r, 1.0, U - v) * (U - v) / m;
  };
  double v = 0, t = 0;
  const double h = 5e-7;
  for (double t_check : {0.001, 0.01}) {
    while (t < t_check - 2.5e-6 - 1e-12) {
      const double k1 = accel(v), k2 = accel(v + 0.5 * h * k1), k3 = accel(v + 0.5 * h * k2),
                   k4 = accel(v + h * k3);
      v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
    }
    const std::uint64_t steps =
        std::uint64_t(std::llround(t_check / 5e-6)) - w.get<DemClock>().step;
    REQUIRE(sim.advance(steps));
    const Vec3 engine = w.get<ParticleState>().velocity.get(0);
    MESSAGE("t = ", t_check, " s: ODE ", v, " m/s, engine ", engine.x(), " m/s");
    CHECK(std::abs(engine.x() - v) < 1e-3 * v);
    CHECK(std::abs(engine.y()) + std::abs(engine.z()) < 1e-12);
  }
}

TEST_CASE("the gas receives minus the particles' gas force, to round-off, in both models") {
  // The short H-V pipe with its dense inlet (~1000 particles, many against the wall) for
  // 200 gas steps (particles reach the outlet from ~70 ms). Per closed interval, sum_c V_c S_c
  // against the mean over the sub-steps of sum_p f_p as the particles felt it (simplified: drag +
  // f_B; traditional: the drag, f_B being balanced by the gas's -eps_g grad p), summed
  // independently in slot order; also against the pending sums the particles paid (including those
  // that left through the outlet mid-interval). Round-off of ~1e5 terms: 1e-12 of the largest
  // exchange.
  for (const std::string model : {"simplified", "traditional"}) {
    CAPTURE(model);
    Simulation sim(test::scene(
        "tests/scenes/pipe_inlet.toml",
        {"gas.model=" + model, "gas.inlet_velocity=11.9", "scene.duration=0.1", "scene.seed=5"}));
    const RunResult result = run_quietly(sim);
    REQUIRE(result.completed);
    const CouplingReport& r = sim.world().get<CouplingReport>();
    REQUIRE(r.exchange.size() == 200);
    double scale = 0, worst_felt = 0, worst_paid = 0;
    const bool traditional = model == "traditional";
    for (std::size_t k = 0; k < r.exchange.size(); ++k) {
      scale = std::max(scale, r.exchange[k].norm());
      worst_felt = std::max(
          worst_felt, (r.exchange[k] - (traditional ? r.felt_drag[k] : r.felt_force[k])).norm());
      worst_paid = std::max(worst_paid, (r.exchange[k] - r.particle_force[k]).norm());
    }
    MESSAGE(model, ": largest exchange ", scale, " N, mismatch felt ", worst_felt / scale,
            ", paid ", worst_paid / scale);
    CHECK(scale > 1e-4); // a real exchange (the drag on ~1000 particles)
    CHECK(worst_felt < 1e-12 * scale);
    CHECK(worst_paid < 1e-12 * scale);
    CHECK(int(sim.world().get<ParticleCounts>().removed_outlet) > 0); // leavers paid too
    CHECK(sim.world().get<CouplingReport>().leaving_deposits > 0);
  }
}

TEST_CASE("the deposited solids volume equals the particles' volume, wall-touching included") {
  // Traditional model: after the last closed interval, sum_c V_c (1 - eps_g,c) over the
  // fluid cells equals sum_p V_p (no cell clamped here), to round-off; most particles have
  // a kernel reaching the wall (within 1.5 cells of it), where it is normalised over the
  // fluid part of the cells, and some touch the wall itself.
  Simulation sim(
      test::scene("tests/scenes/pipe_inlet.toml",
                  {"gas.model=traditional", "gas.inlet_velocity=11.9", "scene.duration=0.02"}));
  REQUIRE(run_quietly(sim).completed);
  const World& w = sim.world();
  const FluidGrid& grid = w.get<FluidGrid>();
  const auto& eps = w.get<GasVolumeFraction>().eps_g;
  double solids = 0, particles = 0;
  for (std::size_t c = 0; c < grid.n_fluid; ++c)
    solids += grid.volume_fraction[c] * grid.h * grid.h * grid.h * (1.0 - eps[c]);
  const auto& props = w.get<ParticleProperties>();
  const auto& state = w.get<ParticleState>();
  const PipeSystem& pipe = *w.get<Walls>().pipe;
  std::size_t touching = 0, kernel_at_wall = 0;
  for (std::size_t p = 0; p < props.size(); ++p) {
    particles += sphere_volume(props.radius[p]);
    PipeWallPoint q;
    if (!pipe_wall_query_within(pipe, state.position.get(p), 1.5 * grid.h, q)) continue;
    ++kernel_at_wall;
    if (-q.signed_distance < 1.5 * props.radius[p]) ++touching;
  }
  MESSAGE(props.size(), " particles: ", kernel_at_wall, " with a kernel reaching the wall, ",
          touching, " within half a radius of it");
  REQUIRE(w.get<CouplingReport>().eps_clamped == 0);
  CHECK(kernel_at_wall > props.size() / 3);
  CHECK(touching > 5);
  CHECK(std::abs(solids - particles) < 1e-12 * particles);
}

TEST_CASE("with no particles the traditional model gives the simplified model's gas field") {
  // eps_g = 1 everywhere: every eps factor is exactly 1 and d eps/dt exactly 0, so the two
  // models must agree to the last bit (the traditional path only multiplies by ones).
  const PipeSystem pipe = build_single_bend_pipe(0.05, 0.2, 0.05, 0.3);
  GasSolverSettings s;
  s.inlet_velocity = 11.9;
  s.inlet_profile = InletProfile::developed;
  GasSolverSettings t = s;
  t.model = GasModel::traditional;
  GasRig simplified(pipe, s), traditional(pipe, t);
  simplified.steps(40);
  traditional.steps(40);
  double worst = 0;
  for (int a = 0; a < 3; ++a)
    for (std::size_t c = 0; c < simplified.velocity().u.size(); ++c)
      worst = std::max(worst, std::abs(simplified.velocity().u.component(a)[c] -
                                       traditional.velocity().u.component(a)[c]));
  CHECK(worst == 0.0);
  CHECK(simplified.pressure().p == traditional.pressure().p);
}

TEST_CASE("coupled runs: 1 and 2 threads give bitwise-identical results on the parallel paths") {
  // Every particle loop forced parallel (dem.serial_below = coupling.serial_below = 0): the
  // DEM loops, the refresh, the slab-grouped deposition and the gas step all take their
  // parallel paths; with overlap the gas step also runs beside the DEM sub-steps.
  for (const std::string model : {"simplified", "traditional"})
    for (const std::string overlap : {"false", "true"}) {
      CAPTURE(model);
      CAPTURE(overlap);
      std::vector<Vec3> position[2];
      std::vector<double> source[2], seen[2], received[2];
      std::size_t threads_seen[2] = {0, 0}, groups[2] = {0, 0};
      std::uint64_t helper_chunks[2] = {0, 0}, parallel_loops[2] = {0, 0};
      for (int k = 0; k < 2; ++k) {
        tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(k + 1));
        Simulation sim(
            test::scene("tests/scenes/pipe_inlet.toml",
                        {"gas.model=" + model, "coupling.overlap=" + overlap,
                         "gas.inlet_velocity=11.9", "scene.duration=0.012", "dem.serial_below=0",
                         "dem.parallel_grain=64", "coupling.serial_below=0"}));
        RunOptions options;
        options.progress = false;
        REQUIRE(run(sim, options).completed);
        const World& w = sim.world();
        for (std::size_t p = 0; p < w.get<ParticleState>().size(); ++p)
          position[k].push_back(w.get<ParticleState>().position.get(p));
        source[k] = w.get<GasMomentumSource>().S.x;
        seen[k] = w.get<ParticleGasState>().gas_velocity.z; // the wall layer included
        for (const Vec3& r : w.get<GasMonitor>().exchange_received)
          received[k].push_back(r.x());
        threads_seen[k] = w.get<CouplingReport>().max_threads;
        groups[k] = w.get<CouplingReport>().max_concurrent_groups;
        helper_chunks[k] = w.get<DemSettings>().parallel.helper_chunks.load();
        parallel_loops[k] = w.get<DemSettings>().parallel.parallel_loops.load();
      }
      REQUIRE(position[0].size() > 200);
      CHECK(position[0] == position[1]);
      CHECK(source[0] == source[1]);
      CHECK(seen[0] == seen[1]);
      CHECK(received[0] == received[1]);
      // The parallel paths ran at both thread counts: the deposition's concurrent slab groups
      // and the DEM's parallel loops. Whether the second thread took a share depends on the
      // machine's load (with overlap it is busy with the gas step), so that is reported, not
      // required.
      CHECK(groups[0] > 1);
      CHECK(groups[1] > 1);
      CHECK(parallel_loops[0] > 0);
      CHECK(parallel_loops[1] > 0);
      WARN(threads_seen[1] == 2);
      WARN(helper_chunks[1] > 0);
    }
}

TEST_CASE("coupled runs with overlap: the worker team helps the DEM and changes nothing") {
  // With overlap, the gas thread serves the DEM's compute loops once its step is done
  // (docs/architecture.md, "The worker team"). On the 5 mm grid above the gas step outlasts
  // the small DEM interval, so the team never gets a helper; on a 12.5 mm grid with 200 DEM
  // sub-steps per gas step the gas step is short and the helper takes chunks in most
  // intervals. 1 and 2 threads must agree to the bit, and at 2 threads the helper must have
  // run some chunks. Whether the second thread starts in time is up to the OS: on an idle
  // machine it helps in every run, but with both cores saturated by other processes (ctest
  // -j2 beside a long test) whole runs can pass without it. So a 2-thread run without any
  // helper chunk is repeated, up to four times, every run must match the 1-thread one, and a
  // helper that never came is reported, not failed: the team's own contract, with a helper
  // thread that always serves, is tested in test_work_team.
  struct Result {
    std::vector<Vec3> position;
    std::vector<double> source;
    std::uint64_t helper_chunks = 0;
  };
  auto run = [](std::size_t threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    Simulation sim(
        test::scene("tests/scenes/pipe_inlet.toml",
                    {"gas.model=simplified", "coupling.overlap=true", "gas.inlet_velocity=11.9",
                     "gas.cell_size=0.0125", "gas.dt=1e-3", "scene.duration=0.02",
                     "dem.serial_below=0", "dem.parallel_grain=64", "coupling.serial_below=0"}));
    RunOptions options;
    options.progress = false;
    REQUIRE(elbow::run(sim, options).completed);
    const World& w = sim.world();
    Result r;
    for (std::size_t p = 0; p < w.get<ParticleState>().size(); ++p)
      r.position.push_back(w.get<ParticleState>().position.get(p));
    r.source = w.get<GasMomentumSource>().S.x;
    r.helper_chunks = w.get<DemSettings>().parallel.helper_chunks.load();
    return r;
  };
  const Result one = run(1);
  REQUIRE(one.position.size() > 300);
  CHECK(one.helper_chunks == 0);
  std::uint64_t helped = 0;
  for (int attempt = 0; attempt < 4 && helped == 0; ++attempt) {
    const Result two = run(2);
    CHECK(two.position == one.position);
    CHECK(two.source == one.source);
    helped = two.helper_chunks;
  }
  WARN_MESSAGE(helped > 0, "the second thread never helped: the team path was not exercised");
}
