// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/particles.hpp"
#include "components/pipe_wall_cells.hpp"
#include "components/settings.hpp"
#include "components/wall_wear.hpp"
#include "components/walls.hpp"

namespace elbow {

// Each pipe contact that began this step (WallContacts::pipe_impact, set by wall_contact) is
// an impact: its wall cell, the particle's approach velocity split along and across the wall
// normal, the impact angle, its kinetic energy and the wall volume the Finnie and Oka models
// remove (systems/erosion.hpp), from WearSettings::start on. The velocity is the one the
// contact force has not yet acted on. Serial, in slot order.
void wall_wear(const ParticleState& state, const ParticleProperties& props, const Walls& walls,
               const WallContacts& contacts, const PipeWallCells& cells,
               const WearSettings& settings, const DemClock& clock, WallWear& wear);

} // namespace elbow
