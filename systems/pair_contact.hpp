// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/materials.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"

namespace elbow {

// Hertz-Mindlin particle-particle contacts over the neighbour list: each touching pair's
// force is computed once (in parallel) and gathered per particle in partner-id order,
// so the result depends neither on the thread count nor on the storage order.
void pair_contact(const ParticleState& state, const ParticleProperties& props,
                  const MaterialTable& materials, const DemSettings& settings,
                  NeighbourList& list, ContactForces& forces);

} // namespace elbow
