// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/particle_rows.hpp"
#include "components/population.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Inserts particles over the pipe's inlet face at the requested solids mass flux: each
// size class is owed its mass fraction of G_s A dt each step and gets a particle whenever a
// whole one of its next diameter is owed (then that class's next diameter is drawn,
// components/size_distribution.hpp). Positions are drawn uniformly over the face (clear of the
// wall) and up to one step's travel inside it; a draw that would overlap a particle is redrawn, and
// after 32 failed draws the particle waits for the next step (the mass stays owed). A new particle
// gets a new row in every per-particle component.
void inlet_insertion(const Walls& walls, const DemSettings& settings, const DemClock& clock,
                     Inlet& inlet, ParticleRows rows, ParticleCounts& counts);

} // namespace elbow
