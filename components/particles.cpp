// SPDX-License-Identifier: MIT
#include "components/particles.hpp"
#include <numbers>

namespace elbow {

void append_particle(ParticleState& state, ParticleProperties& props, std::uint64_t id,
                     const Vec3& position, const Vec3& velocity, const Vec3& angular_velocity,
                     double radius, double density, std::uint16_t material) {
  state.position.push_back(position);
  state.velocity.push_back(velocity);
  state.angular_velocity.push_back(angular_velocity);
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  props.radius.push_back(radius);
  props.mass.push_back(mass);
  props.inertia.push_back(0.4 * mass * radius * radius);
  props.material.push_back(material);
  props.id.push_back(id);
}

} // namespace elbow
