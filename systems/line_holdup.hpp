// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/fluid_grid.hpp"
#include "components/gas_fields.hpp"
#include "components/line_holdup.hpp"
#include "components/particles.hpp"
#include "components/population.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Every LineHoldup::every gas steps: how many particles each piece of the pipe holds and how
// many of them rest on its wall (in wall contact and slower than settled_speed), with the
// inserted and outlet counts so far, and the force the particles took from the gas in each
// piece over the interval just closed (GasMomentumSource). At the end of a gas interval,
// after coupling_close_interval, serial.
void line_holdup(const Walls& walls, const FluidGrid& grid, const GasMomentumSource& source,
                 const GasClock& gas_clock, const DemClock& clock, const ParticleState& state,
                 const WallContacts& contacts, const ParticleCounts& counts, LineHoldup& holdup);

} // namespace elbow
