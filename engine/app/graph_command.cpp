// SPDX-License-Identifier: MIT
// `elbow graph SCENE`: the stages the scene's Simulation runs, each with its systems, what
// they read and write and the edges derived from that (docs/design.md, "Stages and
// the schedule"), and what one tick does.
#include "engine/app/exit_codes.hpp"
#include "engine/app/scene_commands.hpp"
#include "engine/run/simulation.hpp"
#include <fmt/format.h>

namespace elbow {

void add_graph_command(CLI::App& elbow, GraphCommand& command) {
  command.app = elbow.add_subcommand("graph", "Print the task graph a scene runs");
  command.app->add_option("scene", command.args.scene, "Scene file (TOML)")->required();
  command.app->add_option("--set", command.args.overrides, "Override a scene key: key=value");
}

int run_graph_command(const GraphCommand& command) {
  const Params params = Params::load(command.args.scene, command.args.overrides);
  const Simulation sim(params);
  const SceneInfo& info = sim.info();
  fmt::print("scene {} ({}), model {}\n", info.name, command.args.scene, model_name(info));
  if (info.gas) fmt::print("{}", sim.gas_stage().describe());
  if (info.dem) fmt::print("{}{}", sim.setup_stage().describe(), sim.step_stage().describe());
  if (info.gas && info.dem) {
    fmt::print("{}{}", sim.coupling_close_stage().describe(),
               sim.coupling_freeze_stage().describe());
    const bool overlap = sim.world().get<CouplingSettings>().overlap;
    if (overlap) // checked when the Simulation was built (engine/run/simulation.cpp)
      fmt::print("schedule: 'gas_step' beside 'setup' and 'dem_step' (no component that one "
                 "writes is read or written by the other; DEM and gas clocks apart)\n");
    fmt::print("each tick: {} DEM steps on the frozen gas field {} the gas step; then "
               "'coupling_close' and 'coupling_freeze'\n",
               info.dem_steps_per_gas_step,
               overlap ? "beside (coupling.overlap: the gas takes the previous interval's "
                         "reaction)"
                       : "before");
  }
  return exit_ok;
}

} // namespace elbow
