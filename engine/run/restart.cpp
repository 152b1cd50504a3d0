// SPDX-License-Identifier: MIT
#include "engine/run/restart.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/scene/restart_match.hpp"

namespace elbow {

void write_checkpoint(const Simulation& sim, const std::string& path) {
  write_checkpoint(sim.world(),
                   CheckpointRecord{sim.info().file, sim.restart_config_text(),
                                    sim.restart_overrides(), sim.ticks_done(), sim.time(),
                                    sim.is_set_up()},
                   path);
}

void read_checkpoint(Simulation& sim, const Params& params, const std::string& path) {
  check_restart_matches(params, read_checkpoint_header(path), path);
  World world = sim.world();
  const bool set_up = read_checkpoint_state(world, path);
  sim.restore(std::move(world), set_up);
}

} // namespace elbow
