// SPDX-License-Identifier: MIT
#include "systems/integrator.hpp"
#include "systems/parallel.hpp"

namespace elbow {
namespace {

void half_kick(const ParticleProperties& props, const WallForces& wall,
               const ContactForces& contact, const FluidForces& fluid,
               const DemSettings& settings, ParticleState& state, std::size_t i) {
  const double h = 0.5 * settings.dt;
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
  // Fixed summation order: wall, contact, fluid.
  if (i < wall.force.size()) f += wall.force.get(i), t += wall.torque.get(i);
  if (i < contact.force.size()) f += contact.force.get(i), t += contact.torque.get(i);
  if (i < fluid.force.size()) f += fluid.force.get(i), t += fluid.torque.get(i);
  state.velocity.add(i, h * (f / props.mass[i] + settings.gravity));
  state.angular_velocity.add(i, (h / props.inertia[i]) * t);
}

} // namespace

void integrate_kick_drift(const ParticleProperties& props, const WallForces& wall,
                          const ContactForces& contact, const FluidForces& fluid,
                          const DemSettings& settings, ParticleState& state) {
  const double dt = settings.dt;
  for_each_slot(state.size(), [&](std::size_t i) {
    half_kick(props, wall, contact, fluid, settings, state, i);
    state.position.add(i, dt * state.velocity.get(i));
  });
}

void integrate_kick(const ParticleProperties& props, const WallForces& wall,
                    const ContactForces& contact, const FluidForces& fluid,
                    const DemSettings& settings, ParticleState& state) {
  for_each_slot(state.size(),
                [&](std::size_t i) { half_kick(props, wall, contact, fluid, settings, state, i); });
}

} // namespace elbow
