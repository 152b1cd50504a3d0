// SPDX-License-Identifier: MIT
// Particle components (structure of arrays). Index i is the storage slot; `id` is the
// stable identity used for outputs and contact history (slots change on reordering).
#pragma once
#include "components/vec3.hpp"
#include <cstdint>
#include <vector>

namespace elbow {

// Kinematic state, advanced by the integrator.
struct ParticleState {
  Vec3Array position;         // m
  Vec3Array velocity;         // m/s
  Vec3Array angular_velocity; // rad/s
  std::size_t size() const { return position.size(); }
};

// Per-particle constants (spheres).
struct ParticleProperties {
  std::vector<double> radius;  // m
  std::vector<double> mass;    // kg
  std::vector<double> inertia; // kg m^2, 2/5 m R^2
  std::vector<std::uint16_t> material;
  std::vector<std::uint64_t> id;
  std::vector<double> birth_time; // s: when the inlet inserted it (0 for initial particles)
  // Bumped whenever particles are removed or reordered (slots of existing particles
  // change). Appending keeps existing slots and does not bump it.
  std::uint64_t version = 0;
  std::size_t size() const { return radius.size(); }
};

// Force and torque on each particle from one source. Each force source writes its own
// buffer so that sources can run concurrently; the integrator sums them in fixed order.
struct ForceBuffer {
  Vec3Array force;  // N
  Vec3Array torque; // N m
  void reset(std::size_t n) {
    force.assign(n);
    torque.assign(n);
  }
  // Sizes the buffer for n particles without clearing: the caller writes every slot.
  void resize_for_overwrite(std::size_t n) {
    force.resize(n);
    torque.resize(n);
  }
};
struct WallForces : ForceBuffer {};    // particle-wall contacts
struct ContactForces : ForceBuffer {}; // particle-particle contacts
struct FluidForces : ForceBuffer {};   // gas-particle forces (drag, pressure gradient)

// Appends one particle to state and properties only (density from its material); a
// system adds particles with append_particle(ParticleRows, ...), which sizes every other
// per-particle component too (components/particle_rows.hpp).
void append_particle(ParticleState& state, ParticleProperties& props, std::uint64_t id,
                     const Vec3& position, const Vec3& velocity, const Vec3& angular_velocity,
                     double radius, double density, std::uint16_t material);

// Removal, reordering and new rows of every per-particle component: components/particle_rows.hpp.

} // namespace elbow
