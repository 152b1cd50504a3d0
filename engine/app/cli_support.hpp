// SPDX-License-Identifier: MIT
// Pieces of the `elbow` command line shared by its commands: the command as typed, a check
// for positive numbers that names the flag, and the lists of command names (with the
// nearest one to a typo).
#pragma once
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace elbow {

// The command as typed ("elbow run ..."), each argument quoted for a shell where it needs it.
std::string command_line(int argc, char** argv);

// A CLI11 check: a finite number above zero. CLI11 reports a failure as "--flag: message".
const CLI::Validator& positive_finite();

// `elbow`, `elbow help`, `elbow bogus`, `elbow study`, `elbow new bogus`: prints the commands
// that may be typed there (and the nearest name to a typo) and returns the exit code; empty
// when argv names a command (CLI11 parses it).
std::optional<int> check_command_names(const CLI::App& app, int argc, char** argv);

} // namespace elbow
