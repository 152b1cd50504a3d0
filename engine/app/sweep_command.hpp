// SPDX-License-Identifier: MIT
// `elbow sweep SCENE --vary KEY=START:STOP:STEP [--vary ...]`: the state diagram of a line
// (engine/app/sweep.hpp, docs/outputs.md, "Sweeps").
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace elbow {

struct SweepCommand {
  CLI::App* app = nullptr;
  std::string scene, out_dir;
  std::vector<std::string> vary, set;
  int jobs = 1, threads = 0;
  bool no_plot = false;
};
void add_sweep_command(CLI::App& elbow, SweepCommand& command);
int run_sweep_command(SweepCommand& command);

} // namespace elbow
