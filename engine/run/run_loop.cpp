// SPDX-License-Identifier: MIT
#include "engine/run/run_loop.hpp"
#include "engine/io/gas_io.hpp"
#include "engine/io/pipe_surface.hpp"
#include "engine/io/pressure_output.hpp"
#include "engine/io/probe_output.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "engine/io/wear_output.hpp"
#include "engine/run/interrupt.hpp"
#include "engine/run/progress.hpp"
#include "engine/run/restart.hpp"
#include "engine/run/summary.hpp"
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <memory>

namespace elbow {

namespace {

// A gas output that cannot be written or read back is an output error (exit 2, the summary
// marked failed), not the solver's.
template <class F>
void gas_output(F&& io) {
  try {
    io();
  } catch (const GasOutputError& e) {
    throw InputError(e.what());
  }
}

// Every file a run writes, opened at its start and closed at its end: the particle
// snapshots, the gas series, the pipe surface, the restart files, the probes and the summary.
class OutputSinks {
public:
  OutputSinks(Simulation& sim, const RunOptions& options, std::uint64_t snapshot_every,
              std::uint64_t checkpoint_every)
      : sim_(sim), world_(sim.world()), options_(options), snapshot_every_(snapshot_every),
        checkpoint_every_(checkpoint_every) {
    checkpoint_path_ = !options.checkpoint_path.empty() ? options.checkpoint_path
                       : options.out_dir.empty()        ? std::string()
                                                        : options.out_dir + "/checkpoint.h5";
    gas_series_.dir = options.out_dir;
  }

  // The folder, the first snapshot and gas field (on restart: the series continued), the
  // pipe surface. `first`: the ticks already done (> 0 on restart).
  void open(std::uint64_t first) {
    if (options_.out_dir.empty()) return;
    std::error_code ec; // the CLI checked the folder (engine/io/output_dir.hpp); others too
    std::filesystem::create_directories(options_.out_dir, ec);
    if (ec)
      throw InputError(
          fmt::format("{}: cannot create the output folder: {}", options_.out_dir, ec.message()));
    std::filesystem::remove(options_.out_dir + "/summary.json", ec);
    const bool due = snapshot_every_ && first % snapshot_every_ == 0;
    if (sim_.info().dem) {
      snapshots_ =
          std::make_unique<SnapshotWriter>(options_.out_dir, "particles", sim_.resolved_config());
      if (first > 0 && !options_.continued_snapshots.empty())
        snapshots_->carry_over(options_.continued_snapshots, time());
      // The first snapshot, or (on restart) the one due at the restart time.
      if (snapshots_->count() == 0 || due) write_snapshot();
    }
    if (first == 0)
      write_gas();
    else if (sim_.info().gas) { // a restart: continue the gas series already in the folder
      gas_output([&] { resume_fluid_output(gas_series_, time()); });
      // as the particles: the one due at the restart time (the earlier run's last one,
      // written at its end off the interval, is not part of the continued series)
      if (due) write_gas();
    }
    if (const auto& pipe = world_.get<Walls>().pipe)
      write_pipe_surface(pipe_surface(*pipe, world_.get<PipeWallCells>()), options_.out_dir);
  }

  // After tick k of `steps`: the snapshots and restart files due.
  void tick(std::uint64_t k, std::uint64_t steps) {
    if ((snapshot_every_ && k % snapshot_every_ == 0) || k == steps) {
      if (snapshots_) write_snapshot();
      write_gas();
    }
    if ((checkpoint_every_ && k % checkpoint_every_ == 0) || k == steps) checkpoint();
  }
  // An interrupted run: a restart file at tick k unless one was just written.
  void interrupted(std::uint64_t k) {
    if (checkpoint_every_ && k % checkpoint_every_ != 0) checkpoint();
  }
  const std::string& checkpoint_written() const { return checkpoint_written_; }
  bool has_snapshots() const { return snapshots_ != nullptr; }

  // The probes, the files list and summary.json. An interrupted run keeps its snapshots so
  // far as a complete file, and a run the guard stopped keeps the ones written before the
  // blow-up.
  void finish(RunResult& result, bool probes_unused) {
    if (options_.out_dir.empty()) return;
    std::vector<std::string> files;
    auto wrote = [&](const std::string& name) { files.push_back(options_.out_dir + "/" + name); };
    wrote("summary.json");
    const bool keep_snapshots =
        snapshots_ && (result.completed || result.interrupted || result.unstable);
    if (keep_snapshots) wrote("particles.h5"), wrote("particles.xdmf");
    if (sim_.info().gas) {
      wrote("gas.xdmf"), wrote("gas_grid.h5");
      for (const auto& f : gas_series_.files)
        wrote(f);
    }
    if (const auto& pipe = world_.get<Walls>().pipe) {
      wrote("pipe.xdmf"), wrote("pipe.h5");
      if (world_.get<WearSettings>().enabled) { // the wall's impact and wear data on the quads
        const PipeWallCells& cells = world_.get<PipeWallCells>();
        const double window =
            std::max(0.0, result.simulated_time - world_.get<WearSettings>().start);
        const double start = world_.get<WearSettings>().start;
        write_pipe_surface(pipe_surface(*pipe, cells), options_.out_dir,
                           wear_cell_fields(*pipe, cells, world_.get<WallWear>(), window),
                           wear_cell_attributes(*pipe, cells, start, result.simulated_time));
        const std::string png = options_.out_dir + "/wear_map.png";
        std::filesystem::remove(png); // never an earlier run's map
        if (options_.plots && window > 0 && world_.get<WallWear>().total_impacts > 0)
          plot_wear(options_.out_dir, sim_.info().name);
        if (std::filesystem::exists(png)) files.push_back(png);
      }
    }
    // the pressure along the pipe and the per-piece breakdown (docs/outputs.md, "Pressure
    // breakdown"), from the final gas fields
    if (sim_.info().gas && world_.get<Walls>().pipe && world_.get<FluidGrid>().periodic_axis < 0)
      write_pressure_outputs(pressure_along_pipe(world_.get<FluidGrid>(), *world_.get<Walls>().pipe,
                                                 world_.get<GasPressure>()),
                             result.summary.value("pressure_breakdown", nlohmann::json()),
                             options_.out_dir, sim_.info().name, options_.plots, files);
    if (!result.checkpoint.empty()) files.push_back(result.checkpoint);
    result.summary["probes"] =
        probes_unused
            ? nlohmann::json::array()
            : write_probe_outputs(world_.get<ProbeSet>(), options_.out_dir, sim_.info().name,
                                  options_.plots, result.simulated_time, files);
    result.summary["files"] = files;
    if (keep_snapshots) snapshots_->finish();
    snapshots_.reset(); // an unfinished file is removed
    write_json_atomically(options_.out_dir + "/summary.json", result.summary);
  }
  // An output failed: the unfinished snapshot file is removed.
  void abandon() { snapshots_.reset(); }

private:
  Simulation& sim_;
  const World& world_;
  const RunOptions& options_;
  std::uint64_t snapshot_every_, checkpoint_every_;
  std::string checkpoint_path_, checkpoint_written_;
  FluidOutputSeries gas_series_;
  std::unique_ptr<SnapshotWriter> snapshots_;

  double time() const { return sim_.time(); }
  void write_snapshot() {
    const Vec3Array* seen_gas = world_.get<CouplingSettings>().enabled
                                    ? &world_.get<ParticleGasState>().gas_velocity
                                    : nullptr;
    snapshots_->write(world_.get<ParticleState>(), world_.get<ParticleProperties>(), time(),
                      seen_gas);
  }
  void write_gas() {
    if (!sim_.info().gas || options_.out_dir.empty()) return;
    gas_output([&] {
      write_fluid_output(world_.get<FluidGrid>(), gas_output_fields(world_), time(), gas_series_);
    });
  }
  void checkpoint() {
    if (checkpoint_every_ == 0 || checkpoint_path_.empty()) return;
    write_checkpoint(sim_, checkpoint_path_);
    checkpoint_written_ = checkpoint_path_;
  }
};

// Why a tick failed, and what to change.
void record_failure(const Simulation& sim, bool has_snapshots, RunResult& result) {
  const World& world = sim.world();
  const double time = sim.time();
  if (world.get<GasMonitor>().non_finite > 0) {
    result.failure = fmt::format(
        "non-finite gas velocity at t = {:.6g} s (max CFL {:.3g}); reduce gas.dt or refine "
        "nothing else until the CFL is below the sub-stepping limit",
        time, world.get<GasMonitor>().max_cfl);
    return;
  }
  result.unstable = true;
  result.failure =
      fmt::format("{}: the time step is too large for the contact stiffness; run `elbow check` and "
                  "reduce dem.dt{}",
                  world.get<Diagnostics>().fatal_reason,
                  has_snapshots ? " (particles.h5 keeps the snapshots before the blow-up)" : "");
}

// The summary with the probes' notes and window warnings. A scene without particles (a
// gas-only run of a conveying scene, inlet.mass_flux = 0) has nothing for its probes: one
// note instead of a line and a warning per probe. Returns whether the probes went unused.
bool summarise(const Simulation& sim, const RunOptions& options, RunResult& result) {
  result.summary = make_summary(sim, result, options);
  const ProbeSet& probes = sim.world().get<ProbeSet>();
  const bool probes_unused = !sim.info().dem && !probes.probes.empty();
  if (probes_unused)
    result.summary["stability"]["notes"].push_back(
        fmt::format("the scene has no particles (inlet.mass_flux = 0 and no [[particle]]): its {} "
                    "probe(s) are not sampled or written",
                    probes.probes.size()));
  else
    for (const auto& w : probe_window_warnings(probes, result.simulated_time))
      result.summary["stability"]["warnings"].push_back(w);
  return probes_unused;
}

} // namespace

RunResult run(Simulation& sim, const RunOptions& options) {
  RunResult result;
  const double tick = sim.tick_seconds();
  const std::uint64_t steps = std::uint64_t(std::llround(sim.info().duration / tick));
  auto every = [&](double interval) -> std::uint64_t {
    return interval > 0 ? std::max<std::uint64_t>(1, std::uint64_t(std::llround(interval / tick)))
                        : 0;
  };
  OutputSinks sinks(sim, options, every(sim.info().snapshot_interval),
                    every(options.checkpoint_every));
  const std::uint64_t first = sim.ticks_done(); // > 0 on restart
  Progress progress(options.progress, sim.info().duration);
  const auto t0 = ProfileClock::now();
  try {
    sinks.open(first);
    for (std::uint64_t k = first + 1; k <= steps; ++k) {
      const bool ok = sim.advance_tick(options.order);
      result.steps = k;
      if (!ok) {
        record_failure(sim, sinks.has_snapshots(), result);
        break;
      }
      sinks.tick(k, steps);
      result.checkpoint = sinks.checkpoint_written();
      progress.update(sim.time(), k, [&] { return sim.progress_status(); });
      // Between ticks the state is consistent: stop here when asked to.
      if (interrupt_requested() && k < steps) {
        result.interrupted = true;
        sinks.interrupted(k);
        result.checkpoint = sinks.checkpoint_written();
        break;
      }
    }
    if (steps <= first) result.steps = first;
    progress.finish();
    result.wall_seconds = std::chrono::duration<double>(ProfileClock::now() - t0).count();
    result.simulated_time = sim.time();
    result.completed = result.failure.empty() && !result.interrupted;
    const bool probes_unused = summarise(sim, options, result);
    sinks.finish(result, probes_unused);
  } catch (const InputError& e) { // an output could not be written (disk full, permissions)
    sinks.abandon();
    if (!options.out_dir.empty()) {
      result.failure = e.what();
      result.completed = result.interrupted = false;
      result.simulated_time = sim.time();
      try {
        write_json_atomically(options.out_dir + "/summary.json",
                              make_summary(sim, result, options));
      } catch (const InputError&) { // nowhere to say it but stderr
      }
    }
    throw;
  }
  return result;
}

} // namespace elbow
