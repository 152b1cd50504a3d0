// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/particle_rows.hpp"
#include "components/settings.hpp"

namespace elbow {

// Every dem.reorder_interval steps, sorts particle slots along a Z-order curve over cells
// of one diameter (then by id) so that neighbours sit close in memory. Ids, and therefore all
// outputs, are unchanged; forces are gathered in id order, so results are bitwise the same.
// Every per-particle component is permuted alike.
void reorder_particles(const DemSettings& settings, const DemClock& clock, ParticleRows rows);

} // namespace elbow
