// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/materials.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Particle-wall contacts (the law of dem.contact_model) against every plane and the pipe (walls are
// two-sided: a centre that crossed a wall is pushed on through, as in EDEM).
void wall_contact(const ParticleState& state, const ParticleProperties& props, const Walls& walls,
                  const MaterialTable& materials, const DemSettings& settings,
                  WallContacts& contacts, WallForces& forces);

} // namespace elbow
