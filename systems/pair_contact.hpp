// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/materials.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"

namespace elbow {

// Particle-particle contacts (the law of dem.contact_model) over the full neighbour list: each
// particle computes and sums its own contacts in partner-id order (the two entries of a pair are
// exact mirror images), so the result depends neither on the thread count nor on the
// storage order. Also records the largest pair overlap ratio and how many pairs exceed
// dem.overlap_warning, for the stability guard.
void pair_contact(const ParticleState& state, const ParticleProperties& props,
                  const MaterialTable& materials, const DemSettings& settings, NeighbourList& list,
                  ContactForces& forces);

} // namespace elbow
