// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/diagnostics.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Detects NaN/Inf state (fatal), overlaps above the warning ratio and centres that
// crossed a wall, and records each with the particle, step and place.
void stability_guard(const ParticleState& state, const ParticleProperties& props,
                     const WallContacts& wall_contacts, const NeighbourList& neighbours,
                     const Walls& walls, const DemSettings& settings, const DemClock& clock,
                     Diagnostics& diagnostics);

} // namespace elbow
