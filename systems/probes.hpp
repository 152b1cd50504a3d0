// SPDX-License-Identifier: MIT
#pragma once
#include "components/particles.hpp"
#include "components/probes.hpp"
#include "components/settings.hpp"

namespace elbow {

// Records every particle that crossed a probe plane downstream during this step (its
// position one drift earlier was upstream) inside the probe's time window: its mass in
// the bin of its position across the pipe (inner wall 0 -> outer wall 1), and its speed.
// A mass-weighted crossing count is the solids flux through each bin.
void probe_sample(const ParticleState& state, const ParticleProperties& props,
                  const DemSettings& settings, const SimClock& clock, ProbeSet& probes);

} // namespace elbow
