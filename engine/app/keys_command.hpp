// SPDX-License-Identifier: MIT
// `elbow keys [PREFIX]`: the scene-key reference.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace elbow {

struct KeysCommand {
  CLI::App* app = nullptr;
  std::string prefix;
};
void add_keys_command(CLI::App& elbow, KeysCommand& command);
// engine/app/keys_command.cpp: the scene-key reference, all of it or one key or section.
int run_keys_command(const KeysCommand& command);

} // namespace elbow
