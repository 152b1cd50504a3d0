// SPDX-License-Identifier: MIT
// `elbow run SCENE`: loads the scene (or continues a restart file), prepares the output
// folder, runs it (engine/run/run_loop.hpp) and prints the report: steps and wall time,
// the results (engine/app/run_report.hpp), the time per system, notes and warnings.
#include "engine/app/exit_codes.hpp"
#include "engine/app/run_report.hpp"
#include "engine/app/scene_commands.hpp"
#include "engine/io/output_dir.hpp"
#include "engine/run/interrupt.hpp"
#include "engine/run/restart.hpp"
#include "engine/run/run_loop.hpp"
#include <filesystem>
#include <fmt/format.h>

namespace elbow {

namespace {

// A restart file at or past the scene's end has nothing to continue: refused before any
// output is touched (it once "completed", rewriting the folder's summary and series).
void refuse_finished_restart(const std::string& restart, double restart_time, double duration) {
  if (restart_time < duration * (1 - 1e-12)) return;
  throw InputError(fmt::format(
      "{}: the run it holds is at t = {:.6g} s, already at the end (scene.duration = {:.6g} "
      "s): nothing to continue; extend it with --set scene.duration=T (T > {:.6g})",
      restart, restart_time, duration, restart_time));
}

// Restores the restart file into `sim` and says where its outputs are continued. Returns
// whether the run continues in the folder the restart file is in.
bool continue_restart(const RunCommand& c, const Params& params, double restart_time,
                      Simulation& sim, std::string& out_dir, RunOptions& options) {
  read_checkpoint(sim, params, c.restart);
  refuse_finished_restart(c.restart, restart_time, sim.info().duration);
  const std::filesystem::path from = std::filesystem::path(c.restart).parent_path();
  const std::string from_dir = from.empty() ? "." : from.string();
  if (out_dir.empty()) out_dir = from_dir;
  std::error_code ec;
  const bool continuing = std::filesystem::equivalent(out_dir, from_dir, ec);
  if (std::filesystem::exists(from_dir + "/particles.h5"))
    options.continued_snapshots = from_dir + "/particles.h5";
  return continuing;
}

// What the run did, on stdout (results) and stderr (notes, warnings, failure); the exit code.
int report(const Simulation& sim, const RunResult& result, int threads) {
  // --quiet hides the progress lines only: the results, notes, warnings and errors still show.
  fmt::print("{}: {}, {:.6g} s simulated in {:.3f} s wall on {} thread(s)\n", sim.info().name,
             steps_text(result.summary), result.simulated_time, result.wall_seconds, threads);
  fmt::print("{}", run_report(result.summary, sim.info()));
  fmt::print("time per system:\n{}", sim.profiler().table(result.wall_seconds));
  std::fflush(stdout);
  for (const auto& w : result.summary["stability"]["notes"])
    fmt::print(stderr, "note: {}\n", w.get<std::string>());
  for (const auto& w : result.summary["stability"]["warnings"])
    if (w.get<std::string>() != result.failure)
      fmt::print(stderr, "warning: {}\n", w.get<std::string>());
  if (result.interrupted) {
    fmt::print(stderr, "elbow: interrupted at t = {:.6g} s{}\n", result.simulated_time,
               result.checkpoint.empty()
                   ? " (no restart file: use --checkpoint-every to be able to continue)"
                   : fmt::format("; continue with: elbow run --restart {}", result.checkpoint));
    return exit_interrupted;
  }
  if (!result.completed) {
    fmt::print(stderr, "elbow: run failed: {}\n", result.failure);
    return exit_unstable;
  }
  return exit_ok;
}

} // namespace

void add_run_command(CLI::App& elbow, RunCommand& c, int& threads) {
  CLI::App* run = c.app = elbow.add_subcommand("run", "Run a scene");
  run->add_option("scene", c.args.scene,
                  "Scene file (TOML); with --restart, default: the restart file's scene");
  run->add_option("--set", c.args.overrides, "Override a scene key: key=value (TOML value)");
  run->add_option("--threads", threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--out", c.out_dir, "Output directory (default: out/<scene name>)");
  run->add_flag("--quiet", c.quiet, "No progress output");
  run->add_flag("--force", c.force, "Overwrite the outputs of an earlier run in the --out folder");
  run->add_option("--checkpoint-every", c.checkpoint_every,
                  "Write a restart file OUT/checkpoint.h5 every T s of simulated time (and on "
                  "SIGINT/SIGTERM and at the end)")
      ->check(CLI::PositiveNumber);
  run->add_option("--restart", c.restart,
                  "Continue the run saved in this restart file (default --out: its folder)");
  run->add_option("--schedule", c.schedule,
                  "ordered: stage nodes in dependency order, each system parallel inside; "
                  "graph: independent nodes also run concurrently (oneTBB flow graph)")
      ->check(CLI::IsMember({"ordered", "graph"}));
}

int run_run_command(RunCommand& c, int threads, const std::string& command_line) {
  double restart_time = -1; // s, the checkpoint's time when continuing a run
  if (!c.restart.empty()) {
    const CheckpointHeader header = read_checkpoint_header(c.restart); // refuses a bad file
    if (c.args.scene.empty()) c.args.scene = header.scene_file;
    // The saved run's overrides first; the ones given now may change restart-safe keys.
    c.args.overrides.insert(c.args.overrides.begin(), header.overrides.begin(),
                            header.overrides.end());
    restart_time = header.time;
  }
  if (c.args.scene.empty()) throw InputError("run: a scene file is required (or --restart FILE)");
  const Params params = Params::load(c.args.scene, c.args.overrides);
  Simulation sim(params);
  RunOptions options;
  std::string out_dir = c.out_dir;
  const bool continuing =
      !c.restart.empty() && continue_restart(c, params, restart_time, sim, out_dir, options);
  if (out_dir.empty()) out_dir = "out/" + sim.info().name;
  prepare_output_dir(out_dir, c.force, continuing);
  if (continuing && !options.continued_snapshots.empty()) {
    // The file is rewritten in place: carry its snapshots over from a copy.
    const std::string copy = out_dir + "/particles.continued.h5";
    std::filesystem::copy_file(options.continued_snapshots, copy,
                               std::filesystem::copy_options::overwrite_existing);
    options.continued_snapshots = copy;
  }
  options.out_dir = out_dir;
  options.threads = threads;
  options.progress = !c.quiet;
  options.order = c.schedule == "ordered" ? StageOrder::declared : StageOrder::graph;
  options.command_line = command_line;
  options.overrides = c.args.overrides;
  options.checkpoint_every = c.checkpoint_every;
  install_interrupt_handlers();
  const RunResult result = run(sim, options);
  if (continuing && !options.continued_snapshots.empty())
    std::filesystem::remove(options.continued_snapshots);
  return report(sim, result, threads);
}

} // namespace elbow
