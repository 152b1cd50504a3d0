// SPDX-License-Identifier: MIT
// `elbow new pipe`: its options (the pieces in the order typed) and the command itself,
// which writes the scene of engine/scene/new_pipe.hpp and loads it before giving it its name.
#pragma once
#include "engine/scene/new_pipe.hpp"
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace elbow {

struct NewPipeCommand {
  CLI::App* app = nullptr; // the `pipe` subcommand
  NewPipeOptions options;
  std::string out;
  bool force = false;
  std::vector<std::string> legs, bends; // as typed; their order comes from the parse order
};

void add_new_pipe_command(CLI::App& new_cmd, NewPipeCommand& command);
// Writes the scene; returns the exit code. Throws InputError for bad flags.
int run_new_pipe_command(NewPipeCommand& command, const std::string& command_line);

} // namespace elbow
