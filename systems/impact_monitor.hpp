// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/diagnostics.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"

namespace elbow {

// Follows particle slot 0: each wall collision (start and end interpolated linearly in
// the signed overlap, speeds before and after, max overlap) and its speed at crossings of
// the monitor plane (the energy test samples the speed at the gap's centre).
void impact_monitor(const ParticleState& state, const WallContacts& wall_contacts,
                    const DemSettings& settings, const DemClock& clock, ImpactMonitor& monitor);

} // namespace elbow
