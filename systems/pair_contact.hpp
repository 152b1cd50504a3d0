// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/materials.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"

namespace elbow {

// Hertz-Mindlin particle-particle contacts for the broadphase pairs. Tangential history
// is carried over by the pair of stable ids; forces are computed per contact and
// gathered per particle in contact order, so results do not depend on the thread count.
void pair_contact(const ParticleState& state, const ParticleProperties& props,
                  const MaterialTable& materials, const DemSettings& settings,
                  const NeighbourPairs& pairs, PairContacts& contacts, ContactForces& forces);

} // namespace elbow
