// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/line_holdup.hpp"
#include "components/particles.hpp"
#include "components/population.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Every LineHoldup::every gas steps: how many particles each piece of the pipe holds and how
// many of them rest on its wall (in wall contact and slower than settled_speed), with the
// inserted and outlet counts so far. At the end of a gas interval, serial.
void line_holdup(const Walls& walls, const GasClock& gas_clock, const DemClock& clock,
                 const ParticleState& state, const WallContacts& contacts,
                 const ParticleCounts& counts, LineHoldup& holdup);

} // namespace elbow
