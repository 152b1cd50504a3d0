// SPDX-License-Identifier: MIT
// Particle components (structure of arrays). Index i is the storage slot; `id` is the
// stable identity used for outputs and contact history (slots change on reordering).
#pragma once
#include "components/fields.hpp"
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
  static constexpr std::string_view component_name = "ParticleState";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{
        column("position", &ParticleState::position, 1, 0.0, in_snapshots),
        column("velocity", &ParticleState::velocity, 1, 0.0, in_snapshots),
        column("angular_velocity", &ParticleState::angular_velocity, 1, 0.0, in_snapshots)};
  }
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
  static constexpr std::string_view component_name = "ParticleProperties";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{column("radius", &ParticleProperties::radius, 1, 0.0, in_snapshots),
                      column("mass", &ParticleProperties::mass, 1, 0.0),
                      column("inertia", &ParticleProperties::inertia, 1, 0.0),
                      column("material", &ParticleProperties::material, 1, std::uint16_t(0)),
                      column("id", &ParticleProperties::id, 1, std::uint64_t(0), in_snapshots),
                      column("birth_time", &ParticleProperties::birth_time, 1, 0.0),
                      field("version", &ParticleProperties::version)};
  }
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
  static constexpr std::string_view component_name = "ForceBuffer";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{column("force", &ForceBuffer::force, 1, 0.0),
                      column("torque", &ForceBuffer::torque, 1, 0.0)};
  }
};
// Particle-wall contacts.
struct WallForces : ForceBuffer {
  static constexpr std::string_view component_name = "WallForces";
};
// Particle-particle contacts.
struct ContactForces : ForceBuffer {
  static constexpr std::string_view component_name = "ContactForces";
};
// Gas-particle forces (drag, pressure gradient). The torque stays zero (the gas exerts none
// on a sphere here), and the integrator does not read it.
struct FluidForces : ForceBuffer {
  static constexpr std::string_view component_name = "FluidForces";
};

// Appends one particle to state and properties only (density from its material); a
// system adds particles with append_particle(ParticleRows, ...), which sizes every other
// per-particle component too (components/particle_rows.hpp).
void append_particle(ParticleState& state, ParticleProperties& props, std::uint64_t id,
                     const Vec3& position, const Vec3& velocity, const Vec3& angular_velocity,
                     double radius, double density, std::uint16_t material);

// Removal, reordering and new rows of every per-particle component: components/particle_rows.hpp.

} // namespace elbow
