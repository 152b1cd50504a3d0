// SPDX-License-Identifier: MIT
// The scene builder's sections (engine/scene/scene_builder.hpp), one concern each, called
// in this order by build_scene. Each reads its typed parameters (engine/scene/scene_params.hpp)
// and fills its components; `p` locates an error at its key's line.
#pragma once
#include "engine/core/world.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/scene_info.hpp"
#include "engine/scene/scene_params.hpp"
#include "engine/scene/timestep_check.hpp"
#include "systems/work_team.hpp"
#include <cstdint>

namespace elbow {

struct MaterialIds {
  std::uint16_t particle = 0, wall = 0;
};

// engine/scene/build_dem.cpp
MaterialIds build_materials(const SceneParams& sp, World& world);
void build_planes(const SceneParams& sp, World& world, std::uint16_t wall_material);
// The [[particle]] list and particles.file; returns their largest initial speed.
double build_particles(const Params& p, const SceneParams& sp, World& world,
                       std::uint16_t particle_material);
void build_impact_monitor(const Params& p, const SceneParams& sp, World& world);
void build_wear(const SceneParams& sp, World& world, bool dem);
// Neighbour-list skin, reordering, loop grain, the runaway-speed guard, the elastic check.
void build_dem_settings(const SceneParams& sp, World& world, const SceneInfo& info);

// engine/scene/build_pipe.cpp: the pipe, its inlet and its probes (nothing without
// geometry.diameter).
void build_pipe(const Params& p, const SceneParams& sp, World& world, std::uint16_t wall_material);
void build_inlet(const Params& p, const SceneParams& sp, World& world,
                 std::uint16_t particle_material);
void build_probes(const Params& p, const SceneParams& sp, World& world);

// engine/scene/build_gas.cpp
void build_gas(const Params& p, const SceneParams& sp, World& world, SceneInfo& info,
               GasCflReport& cfl);
void build_coupling(const SceneParams& sp, World& world, SceneInfo& info, WorkTeam& team);

// engine/scene/scene_builder.cpp
void set_impact_speed(const SceneParams& sp, const World& world, SceneInfo& info,
                      double initial_speed);
TimestepReport check_scene_timestep(const Params& p, const SceneParams& sp, const World& world,
                                    const SceneInfo& info, const MaterialIds& ids);

} // namespace elbow
