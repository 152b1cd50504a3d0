// SPDX-License-Identifier: MIT
// The `elbow` command line: run, check, graph, keys, study, sweep, new (one file per command in
// engine/app/, docs/design.md, "Layers"). Here: the parse, the thread limit, the dispatch and the
// exit codes.
#include "elbow_revision.hpp" // generated at build time: ELBOW_VERSION, ELBOW_GIT_REVISION
#include "engine/app/cli_support.hpp"
#include "engine/app/exit_codes.hpp"
#include "engine/app/keys_command.hpp"
#include "engine/app/new_pipe_command.hpp"
#include "engine/app/scene_commands.hpp"
#include "engine/app/study_command.hpp"
#include "engine/app/sweep_command.hpp"
#include "engine/core/input_error.hpp"
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fmt/format.h>
#include <hdf5.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <thread>

namespace {

using namespace elbow;

struct Commands {
  int threads = 0; // --threads of run and study
  RunCommand run;
  CheckCommand check;
  GraphCommand graph;
  KeysCommand keys;
  StudyCommand study;
  SweepCommand sweep;
  NewPipeCommand new_pipe;
};

void add_commands(CLI::App& app, Commands& c) {
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       fmt::format("elbow {} (git {})", ELBOW_VERSION, ELBOW_GIT_REVISION));
  add_run_command(app, c.run, c.threads);
  add_check_command(app, c.check);
  add_graph_command(app, c.graph);
  add_keys_command(app, c.keys);
  add_study_command(app, c.study, c.threads);
  add_sweep_command(app, c.sweep);
  auto* new_cmd = app.add_subcommand("new", "Write a new scene file");
  new_cmd->require_subcommand(1);
  add_new_pipe_command(*new_cmd, c.new_pipe);
}

int dispatch(Commands& c, const std::string& command_line, int threads) {
  if (*c.keys.app) return run_keys_command(c.keys);
  if (*c.new_pipe.app) return run_new_pipe_command(c.new_pipe, command_line);
  if (*c.study.app) return run_study_command(c.study);
  if (*c.sweep.app) return run_sweep_command(c.sweep);
  if (*c.check.app) return run_check_command(c.check);
  if (*c.graph.app) return run_graph_command(c.graph);
  return run_run_command(c.run, threads, command_line);
}

int run_main(int argc, char** argv) {
  CLI::App app{"Elbow: CFD-DEM for dilute pneumatic conveying through pipe bends"};
  Commands commands;
  add_commands(app, commands);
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
  const int n_threads = commands.threads > 0
                            ? commands.threads
                            : int(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(n_threads));
  // Everything runs inside an arena of n_threads: under a bare global_control, oneTBB
  // 2021.8's static_partitioner leaves proxy tasks behind on every parallel loop (oneTBB issue
  // #1403): a 3 s coupled run on one thread grew to 1.07 GB instead of 70 MB.
  tbb::task_arena arena(n_threads);
  const std::string typed = command_line(argc, argv);
  return arena.execute([&] { return dispatch(commands, typed, n_threads); });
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
