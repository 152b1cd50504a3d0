// SPDX-License-Identifier: MIT
// `elbow study overlap|timestep`: the paper's Section 3 studies (docs/studies.md), on the
// shipped scenes by default.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace elbow {

struct StudyCommand {
  CLI::App *app = nullptr, *overlap = nullptr, *timestep = nullptr;
  std::string scene, out_dir;
  std::vector<double> shear_moduli, speeds, fractions;
  int collisions = 500;
};
void add_study_command(CLI::App& elbow, StudyCommand& command, int& threads);
int run_study_command(StudyCommand& command);

} // namespace elbow
