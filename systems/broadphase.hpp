// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"

namespace elbow {

// Verlet-list broadphase. Rebuilds the neighbour list (pairs closer than R_i + R_j + skin,
// skin = dem.skin_ratio * R_max) when a particle has moved more than skin/2 since the last
// build or the population changed; otherwise leaves it alone. The build bins particles
// into a spatial hash of cubic cells (edge 2 R_max + skin, counting sort, O(n)) and
// carries each surviving pair's tangential history over by id.
void broadphase(const ParticleState& state, const ParticleProperties& props,
                const DemSettings& settings, NeighbourList& list);

} // namespace elbow
