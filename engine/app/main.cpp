// SPDX-License-Identifier: MIT
// The `elbow` command line: run, check, graph, keys, study, new.
#include "engine/app/cli_support.hpp"
#include "engine/app/exit_codes.hpp"
#include "engine/app/new_pipe_command.hpp"
#include "engine/app/run_report.hpp"
#include "engine/app/studies.hpp"
#include "engine/io/data_files.hpp"
#include "engine/io/output_dir.hpp"
#include "engine/run/interrupt.hpp"
#include "engine/run/restart.hpp"
#include "engine/run/simulation.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/scene_keys.hpp"
#include "engine/scene/suggest.hpp"
#include "engine/scene/timestep_check.hpp"
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fmt/format.h>
#include <hdf5.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <thread>

namespace {

using namespace elbow;

// A study's own scene, shipped with the binary (engine/io/data_files.hpp).
std::string default_scene(const char* name) {
  try {
    return data_file(std::string("scenes/") + name);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
}

#ifndef ELBOW_GIT_REVISION
#define ELBOW_GIT_REVISION "unknown"
#endif

int run_main(int argc, char** argv) {
  CLI::App app{"Elbow: CFD-DEM for dilute pneumatic conveying through pipe bends"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       fmt::format("elbow {} (git {})", ELBOW_VERSION, ELBOW_GIT_REVISION));
  std::string scene;
  std::vector<std::string> overrides;
  int threads = 0;
  std::string out_dir;
  bool quiet = false;

  auto* run = app.add_subcommand("run", "Run a scene");
  run->add_option("scene", scene,
                  "Scene file (TOML); with --restart, default: the restart file's scene");
  run->add_option("--set", overrides, "Override a scene key: key=value (TOML value)");
  run->add_option("--threads", threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--out", out_dir, "Output directory (default: out/<scene name>)");
  run->add_flag("--quiet", quiet, "No progress output");
  bool force = false;
  run->add_flag("--force", force, "Overwrite the outputs of an earlier run in the --out folder");
  double checkpoint_every = 0;
  run->add_option("--checkpoint-every", checkpoint_every,
                  "Write a restart file OUT/checkpoint.h5 every T s of simulated time (and on "
                  "SIGINT/SIGTERM and at the end)")
      ->check(CLI::PositiveNumber);
  std::string restart;
  run->add_option("--restart", restart,
                  "Continue the run saved in this restart file (default --out: its folder)");
  std::string schedule = "ordered";
  run->add_option("--schedule", schedule,
                  "ordered: stage nodes in dependency order, each system parallel inside; "
                  "graph: independent nodes also run concurrently (oneTBB flow graph)")
      ->check(CLI::IsMember({"ordered", "graph"}));

  auto* check = app.add_subcommand("check", "Assess the scene's DEM time step");
  check->add_option("scene", scene, "Scene file (TOML)")->required();
  check->add_option("--set", overrides, "Override a scene key: key=value");

  auto* graph = app.add_subcommand("graph", "Print the task graph a scene runs");
  graph->add_option("scene", scene, "Scene file (TOML)")->required();
  graph->add_option("--set", overrides, "Override a scene key: key=value");

  auto* keys = app.add_subcommand(
      "keys", "Print the reference of all scene keys (markdown), or of one key or section");
  std::string key_prefix;
  keys->add_option("prefix", key_prefix, "A key (inlet.mass_flux) or a section (inlet, probe)");

  auto* study = app.add_subcommand("study", "Run a Section 3 study of the paper");
  study->require_subcommand(1);
  std::vector<double> shear_moduli, speeds, fractions;
  auto* overlap = study->add_subcommand("overlap", "Max overlap against shear modulus (Fig. 1)");
  overlap->add_option("--scene", scene, "Scene")
      ->default_str("share/elbow/scenes/wall_impact.toml");
  overlap
      ->add_option("--shear-modulus", shear_moduli,
                   "Shear moduli G [Pa] (default 1e3..1e9, 1-2-5 per decade)")
      ->check(positive_finite());
  overlap->add_option("--speed", speeds, "Impact speeds [m/s] (default 1 4 7)")
      ->check(positive_finite());
  overlap->add_option("--out", out_dir, "Output directory (default out/study_overlap)");
  overlap->add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 1024));
  auto* timestep = study->add_subcommand("timestep", "Energy-conservation test (Fig. 3)");
  int collisions = 500;
  timestep->add_option("--scene", scene, "Scene")
      ->default_str("share/elbow/scenes/energy_test.toml");
  timestep->add_option("--shear-modulus", shear_moduli, "Shear moduli G [Pa] (default 1e9 1e7)")
      ->check(positive_finite());
  timestep->add_option("--fraction", fractions, "Fractions C of dt = C sqrt(m/k_n)")
      ->check(positive_finite());
  timestep->add_option("--collisions", collisions, "Collisions per case")
      ->check(CLI::Range(1, 100000));
  timestep->add_option("--out", out_dir, "Output directory (default out/study_timestep)");
  timestep->add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 1024));

  auto* new_cmd = app.add_subcommand("new", "Write a new scene file");
  new_cmd->require_subcommand(1);
  NewPipeCommand new_pipe;
  add_new_pipe_command(*new_cmd, new_pipe);

  // `elbow help COMMAND` is `elbow COMMAND --help`.
  if (argc == 3 && std::string(argv[1]) == "help") {
    std::vector<std::string> args = {argv[0], argv[2], "--help"};
    std::vector<char*> ptrs;
    for (auto& a : args)
      ptrs.push_back(a.data());
    return run_main(int(ptrs.size()), ptrs.data());
  }
  // `elbow`, `elbow help`, `elbow bogus`, `elbow study`: what may be typed, and the nearest.
  if (const auto code = check_command_names(app, argc, argv)) return *code;

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "elbow: command line: {}\n", e.what());
    return exit_bad_input;
  }
  const int n_threads =
      threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(n_threads));
  // Everything runs inside an arena of n_threads: under a bare global_control, oneTBB
  // 2021.8's static_partitioner leaves proxy tasks behind on every parallel loop (oneTBB issue
  // #1403): a 3 s coupled run on one thread grew to 1.07 GB instead of 70 MB.
  tbb::task_arena arena(n_threads);
  return arena.execute([&]() -> int {
    if (*keys) {
      if (key_prefix.empty()) {
        fmt::print("{}", scene_keys_markdown());
        return exit_ok;
      }
      const std::string text = scene_keys_text(key_prefix);
      if (text.empty()) {
        std::vector<std::string> names;
        for (const auto& k : scene_keys())
          names.emplace_back(k.name);
        const std::string near = nearest_name(key_prefix, names);
        throw InputError(fmt::format("keys {}: no such key or section{}", key_prefix,
                                     near.empty() ? "" : fmt::format(" (did you mean {}?)", near)));
      }
      fmt::print("{}", text);
      return exit_ok;
    }
    if (*new_pipe.app) return run_new_pipe_command(new_pipe, command_line(argc, argv));
    if (*study) {
      if (*overlap) {
        OverlapStudyOptions o;
        o.scene = scene.empty() ? default_scene("wall_impact.toml") : scene;
        o.out_dir = out_dir.empty() ? "out/study_overlap" : out_dir;
        o.speeds = speeds.empty() ? std::vector<double>{1, 4, 7} : speeds;
        if (shear_moduli.empty())
          for (double decade = 1e3; decade < 2e9; decade *= 10)
            for (double m : {1.0, 2.0, 5.0})
              if (decade * m <= 1e9 * 1.0001) shear_moduli.push_back(decade * m);
        o.shear_moduli = shear_moduli;
        const auto cases = run_overlap_study(o);
        fmt::print("Max normal overlap / particle diameter (Du et al. 2015, Fig. 1)\n{}",
                   overlap_table(cases));
        fmt::print(
            "paper: < 2 % for G > 5e6 Pa at 1 m/s; ~25 % at G = 1e4 Pa (1 m/s); passes through "
            "below 1e4 (1 m/s), 5e4 (4 m/s), 1e5 Pa (7 m/s)\n");
        fmt::print("wrote {0}/overlap.csv and {0}/overlap.png\n", o.out_dir);
        return 0;
      }
      TimestepStudyOptions o;
      o.scene = scene.empty() ? default_scene("energy_test.toml") : scene;
      o.out_dir = out_dir.empty() ? "out/study_timestep" : out_dir;
      o.shear_moduli = shear_moduli.empty() ? std::vector<double>{1e9, 1e7} : shear_moduli;
      o.fractions = fractions.empty() ? std::vector<double>{0.1, 0.2, 0.4, 0.6, 0.8, 0.9,
                                                            1.0, 1.1, 1.2, 1.4, 1.6, 2.0}
                                      : fractions;
      std::sort(o.fractions.begin(), o.fractions.end());
      o.collisions = collisions;
      const auto result = run_timestep_study(o);
      fmt::print(
          "Energy-conservation test, {} collisions, v0 = 7 m/s, e = 1 (Du et al. 2015, Fig. 3)\n{}",
          o.collisions, timestep_table(result, o));
      fmt::print("wrote {0}/timestep.csv and {0}/timestep.png\n", o.out_dir);
      return 0;
    }

    if (*check) overrides.push_back("dem.allow_unstable=true"); // check reports, never refuses
    double restart_time = -1; // s, the checkpoint's time when continuing a run
    if (*run && !restart.empty()) {
      const CheckpointHeader header = read_checkpoint_header(restart); // refuses a bad file
      if (scene.empty()) scene = header.scene_file;
      // The saved run's overrides first; the ones given now may change restart-safe keys.
      overrides.insert(overrides.begin(), header.overrides.begin(), header.overrides.end());
      restart_time = header.time;
    }
    if (scene.empty()) throw InputError("run: a scene file is required (or --restart FILE)");
    const Params params = Params::load(scene, overrides);

    Simulation sim(params);
    if (*graph) {
      fmt::print("scene {} ({}), model {}\n", sim.info().name, scene, sim.info().model);
      if (sim.info().gas) fmt::print("{}", sim.gas_stage().describe());
      if (sim.info().dem)
        fmt::print("{}{}", sim.setup_stage().describe(), sim.step_stage().describe());
      if (sim.info().gas && sim.info().dem) {
        fmt::print("{}{}", sim.coupling_close_stage().describe(),
                   sim.coupling_freeze_stage().describe());
        const bool overlap = sim.world().get<CouplingSettings>().overlap;
        fmt::print("each tick: {} DEM steps on the frozen gas field {} the gas step; then "
                   "'coupling_close' and 'coupling_freeze'\n",
                   sim.info().dem_steps_per_gas_step,
                   overlap ? "beside (coupling.overlap: the gas takes the previous interval's "
                             "reaction)"
                           : "before");
      }
      return 0;
    }
    if (*check) {
      const auto& dem = sim.timestep_report();
      const auto& gas = sim.gas_cfl_report();
      if (dem.verdict.empty() && gas.verdict.empty())
        throw InputError(
            fmt::format("{}: nothing to check: the scene has no particles and no gas", scene));
      if (!dem.verdict.empty()) fmt::print("{}", dem.text());
      if (!gas.verdict.empty()) fmt::print("{}", gas.text());
      return dem.verdict == "unstable" || gas.verdict == "unstable" ? exit_check_unstable : exit_ok;
    }
    // run
    RunOptions options;
    bool continuing = false;
    if (!restart.empty()) {
      read_checkpoint(sim, params, restart);
      // A checkpoint at or past the end has nothing to continue: refused before any output
      // is touched (it once "completed", rewriting the folder's summary and series).
      if (restart_time >= 0 && !(restart_time < params.real("scene.duration") * (1 - 1e-12)))
        throw InputError(fmt::format(
            "{}: the run it holds is at t = {:.6g} s, already at the end (scene.duration = {:.6g} "
            "s): nothing to continue; extend it with --set scene.duration=T (T > {:.6g})",
            restart, restart_time, params.real("scene.duration"), restart_time));
      const std::filesystem::path from = std::filesystem::path(restart).parent_path();
      const std::string from_dir = from.empty() ? "." : from.string();
      if (out_dir.empty()) out_dir = from_dir;
      std::error_code ec;
      continuing = std::filesystem::equivalent(out_dir, from_dir, ec);
      if (std::filesystem::exists(from_dir + "/particles.h5"))
        options.continued_snapshots = from_dir + "/particles.h5";
    }
    if (out_dir.empty()) out_dir = "out/" + sim.info().name;
    prepare_output_dir(out_dir, force, continuing);
    if (continuing && !options.continued_snapshots.empty()) {
      // The file is rewritten in place: carry its snapshots over from a copy.
      const std::string copy = out_dir + "/particles.continued.h5";
      std::filesystem::copy_file(options.continued_snapshots, copy,
                                 std::filesystem::copy_options::overwrite_existing);
      options.continued_snapshots = copy;
    }
    options.out_dir = out_dir;
    options.threads = n_threads;
    options.progress = !quiet;
    options.sequential = schedule == "ordered";
    options.command_line = command_line(argc, argv);
    options.overrides = overrides;
    options.checkpoint_every = checkpoint_every;
    install_interrupt_handlers();
    const RunResult result = sim.run(options);
    if (continuing && !options.continued_snapshots.empty())
      std::filesystem::remove(options.continued_snapshots);
    // --quiet hides the progress lines only: the results, notes, warnings and errors still show.
    fmt::print("{}: {}, {:.6g} s simulated in {:.3f} s wall on {} thread(s)\n", sim.info().name,
               steps_text(result.summary), result.simulated_time, result.wall_seconds, n_threads);
    fmt::print("{}", run_report(result.summary));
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
  });
}

} // namespace

int main(int argc, char** argv) {
  // Elbow reports HDF5 failures itself, in one line; and it closes every file it opens, so
  // HDF5's exit handler has nothing to do (it crashed on a file whose close had failed:
  // docs/outputs.md, "When an output cannot be written").
  H5dont_atexit();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    return run_main(argc, argv);
  } catch (const elbow::InputError& e) {
    fmt::print(stderr, "elbow: {}\n", e.what());
    return elbow::exit_bad_input;
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "elbow: {}\n", e.what());
    return elbow::exit_bad_input;
  } catch (const std::exception& e) {
    fmt::print(stderr, "elbow: internal error: {} (please report)\n", e.what());
    return elbow::exit_runtime_error;
  }
}
