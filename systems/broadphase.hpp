// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/particles.hpp"

namespace elbow {

// Cell-list broadphase: bins particles into cubic cells of edge 2 R_max and lists every
// pair (i < j) whose spheres overlap, ordered by (i, j).
void broadphase(const ParticleState& state, const ParticleProperties& props,
                NeighbourPairs& pairs);

} // namespace elbow
