// SPDX-License-Identifier: MIT
// `elbow check SCENE`: the DEM time step against the contact's stability and accuracy
// limits, and the gas CFL (docs/studies.md). It reports and never refuses: the scene is
// loaded with dem.allow_unstable = true.
#include "engine/app/exit_codes.hpp"
#include "engine/app/scene_commands.hpp"
#include "engine/run/simulation.hpp"
#include <fmt/format.h>

namespace elbow {

void add_check_command(CLI::App& elbow, CheckCommand& command) {
  command.app = elbow.add_subcommand("check", "Assess the scene's DEM time step");
  command.app->add_option("scene", command.args.scene, "Scene file (TOML)")->required();
  command.app->add_option("--set", command.args.overrides, "Override a scene key: key=value");
}

int run_check_command(CheckCommand& command) {
  command.args.overrides.push_back("dem.allow_unstable=true"); // check reports, never refuses
  const Params params = Params::load(command.args.scene, command.args.overrides);
  const Simulation sim(params);
  const auto& dem = sim.timestep_report();
  const auto& gas = sim.gas_cfl_report();
  if (dem.verdict.empty() && gas.verdict.empty())
    throw InputError(fmt::format("{}: nothing to check: the scene has no particles and no gas",
                                 command.args.scene));
  if (!dem.verdict.empty()) fmt::print("{}", dem.text());
  if (!gas.verdict.empty()) fmt::print("{}", gas.text());
  return dem.verdict == "unstable" || gas.verdict == "unstable" ? exit_check_unstable : exit_ok;
}

} // namespace elbow
