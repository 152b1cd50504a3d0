// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"

namespace elbow {

// Verlet-list broadphase. Rebuilds the neighbour list when some particle has moved more
// than its allowance since the last build, or the population changed; otherwise leaves it
// alone (inserted particles are added by a direct search). The build sorts particles by
// cell (cubic cells of edge 2 (R_max + a_max), radix sort) and sweeps the sorted cells
// column by column with monotone cursors: no hashing, no random lookups. It carries each
// touching pair's tangential history over by id.
void broadphase(const ParticleState& state, const ParticleProperties& props,
                const DemSettings& settings, NeighbourList& list);

} // namespace elbow
