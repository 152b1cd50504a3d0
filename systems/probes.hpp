// SPDX-License-Identifier: MIT
#pragma once
#include "components/coupling.hpp"
#include "components/fluid_grid.hpp"
#include "components/particles.hpp"
#include "components/population.hpp"
#include "components/probes.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Records every particle that crossed a probe plane downstream during this step's drift
// (scheduled right after it, so x - dt v is exactly the position before) inside the probe's
// time window: its mass in the bin of its position across the pipe (inner wall 0 -> outer
// wall 1), and its drift speed. The mass-weighted count of downstream crossings is the
// gross solids flux through each bin (particles falling back are not subtracted).
void probe_sample(const ParticleState& state, const ParticleProperties& props,
                  const DemSettings& settings, const DemClock& clock, ProbeSet& probes);

// t_start = "auto" (ProbeWatch): every watch.every s, the particles in the pipe and the inlet
// and outlet counts; at the first watch where the line is steady over the last watch.span s
// (outlet over inlet within 1 +- tolerance, particles in the pipe changed by at most that
// share), every automatic probe's window opens (t_start = now).
// In a coupled run, at the end of each gas interval inside a probe's window: the gas velocity
// the particles see (the frozen field with its wall layer, systems/coupling/interpolation.hpp)
// along the probe's axis at each bin's centre on the diameter from the inner to the outer
// wall, summed for the mean profile beside the particles'.
void probe_gas_profile(const FluidGrid& grid, const Walls& walls, const CouplingSettings& coupling,
                       const DemClock& clock, const FrozenGasField& field, ProbeSet& probes);

void probe_watch(const ParticleState& state, const ParticleCounts& counts, const DemClock& clock,
                 ProbeSet& probes);

} // namespace elbow
