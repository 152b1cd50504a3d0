// SPDX-License-Identifier: MIT
// Velocity Verlet (symplectic) for translation and rotation of spheres:
//   v += dt/2 a(t); x += dt v;  [forces at t+dt from x(t+dt), v(t+dt/2)];  v += dt/2 a(t+dt)
// Gravity enters as a uniform acceleration. Force buffers that are empty (their system
// is not scheduled) contribute nothing.
#pragma once
#include "components/particles.hpp"
#include "components/settings.hpp"

namespace elbow {

// Half kick with the forces of the previous step, then the drift.
void integrate_kick_drift(const ParticleProperties& props, const WallForces& wall,
                          const ContactForces& contact, const FluidForces& fluid,
                          const DemSettings& settings, ParticleState& state);

// Second half kick with the new forces.
void integrate_kick(const ParticleProperties& props, const WallForces& wall,
                    const ContactForces& contact, const FluidForces& fluid,
                    const DemSettings& settings, ParticleState& state);

} // namespace elbow
