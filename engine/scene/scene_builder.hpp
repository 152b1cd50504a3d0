// SPDX-License-Identifier: MIT
// The scene builder (docs/design.md, "Layers"): turns validated parameters into the
// World they describe: materials and walls, the pipe, inlet and probes, the particles, the
// gas and its coupling, the DEM settings, and the time-step assessment. It refuses, with an
// InputError at the key's line, what the key table alone cannot: a particle that does not
// fit the pipe, a probe past the outlet, an unstable time step.
#pragma once
#include "engine/core/world.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/scene_info.hpp"
#include "engine/scene/timestep_check.hpp"
#include "systems/work_team.hpp"

namespace elbow {

struct BuiltScene {
  SceneInfo info;
  TimestepReport timestep; // empty verdict without particles
  GasCflReport gas_cfl;    // empty verdict without gas
};

// Builds every component of `world` from `params`. `team`: the DEM sub-steps' worker team,
// set into the settings of coupled, overlapped runs (systems/work_team.hpp).
BuiltScene build_scene(const Params& params, World& world, WorkTeam& team);

} // namespace elbow
