// SPDX-License-Identifier: MIT
// `elbow run`, `elbow check` and `elbow graph`: the commands that load a scene and build
// its Simulation. Each has its options struct (filled by CLI11) and a function that does
// the command and returns its exit code (engine/app/exit_codes.hpp).
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace elbow {

// A scene file and its --set overrides, as typed.
struct SceneArgs {
  std::string scene;
  std::vector<std::string> overrides;
};

struct RunCommand {
  CLI::App* app = nullptr;
  SceneArgs args;
  std::string out_dir, restart, schedule = "ordered";
  bool quiet = false, force = false;
  double checkpoint_every = 0;
};
void add_run_command(CLI::App& elbow, RunCommand& command, int& threads);
// engine/app/run_command.cpp
int run_run_command(RunCommand& command, int threads, const std::string& command_line);

struct CheckCommand {
  CLI::App* app = nullptr;
  SceneArgs args;
};
void add_check_command(CLI::App& elbow, CheckCommand& command);
// engine/app/check_command.cpp: the DEM time step and the gas CFL; exit 4 when unstable.
int run_check_command(CheckCommand& command);

struct GraphCommand {
  CLI::App* app = nullptr;
  SceneArgs args;
};
void add_graph_command(CLI::App& elbow, GraphCommand& command);
// engine/app/graph_command.cpp: the stages a scene runs and their task graphs.
int run_graph_command(const GraphCommand& command);

} // namespace elbow
