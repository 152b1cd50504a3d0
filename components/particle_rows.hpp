// SPDX-License-Identifier: MIT
// Per-particle data in one place: the registry of every component that holds one row per
// particle slot, and of each one's columns. Insertion, removal and reordering walk it, so a
// new per-particle field is one line here (a new per-particle component: one entry in
// ParticleRows and its column list). Systems that change the population take ParticleRows,
// which the scheduler reads as a write of each listed component.
//
// Invariant: every column holds rows() * width entries (rows() = particle count). Derived
// per-particle data rebuilt from the positions (NeighbourList, coupling stencils) is not
// listed: it is rebuilt when ParticleProperties::version changes.
#pragma once
#include "components/contacts.hpp"
#include "components/coupling.hpp"
#include "components/particles.hpp"
#include <cstdint>
#include <tuple>
#include <vector>

namespace elbow {

// References to a fixed set of components, passed to a system by value.
template <class... Ts>
struct ComponentRefs {
  std::tuple<Ts&...> parts;
  template <class T>
  T& get() const {
    return std::get<T&>(parts);
  }
  // From anything with get<T>() (the World).
  template <class Source>
  static ComponentRefs from(Source& s) {
    return {std::tie(s.template get<Ts>()...)};
  }
};

// Every component with one row per particle.
using ParticleRows = ComponentRefs<ParticleState, ParticleProperties, WallContacts, WallForces,
                                   ContactForces, FluidForces, ParticleGasState>;

// The columns of each: f(column, entries per particle, value of a new entry).
template <class F>
void for_each_column(ParticleState& s, F&& f) {
  f(s.position, 1, 0.0);
  f(s.velocity, 1, 0.0);
  f(s.angular_velocity, 1, 0.0);
}
template <class F>
void for_each_column(ParticleProperties& p, F&& f) {
  f(p.radius, 1, 0.0);
  f(p.mass, 1, 0.0);
  f(p.inertia, 1, 0.0);
  f(p.material, 1, std::uint16_t(0));
  f(p.id, 1, std::uint64_t(0));
  f(p.birth_time, 1, 0.0);
}
template <class F>
void for_each_column(WallContacts& c, F&& f) {
  constexpr std::size_t w = WallContacts::slots;
  f(c.wall, w, std::int16_t(-1)); // free slot
  f(c.side, w, std::int8_t(0));
  f(c.tangential, w, 0.0);
  f(c.normal_force, w, 0.0);
  f(c.max_overlap, 1, -1e300); // no wall seen yet
  f(c.flags, 1, std::uint8_t(0));
  f(c.clearance, 1, -1.0); // unknown: query the pipe
  f(c.clearance_origin, 1, 0.0);
}
template <class F>
void for_each_column(ForceBuffer& b, F&& f) {
  f(b.force, 1, 0.0); // a new particle has felt no force yet
  f(b.torque, 1, 0.0);
}

template <class F>
void for_each_column(ParticleGasState& g, F&& f) {
  f(g.gas_velocity, 1, 0.0);
  f(g.pressure_force, 1, 0.0);
  f(g.eps_g, 1, 1.0);
  f(g.pending_force, 1, 0.0); // a new particle owes the gas nothing yet
  f(g.pending_beta, 1, 0.0);
  f(g.pending_position, 1, 0.0);
  f(g.pending_steps, 1, 0.0);
  f(g.evaluated, 1, std::uint8_t(0)); // evaluated at the next DEM step
}

// Sizes every column to the particle count (new entries take their column's new value):
// after particles were appended to the state and properties.
void fit_particle_rows(ParticleRows rows);

// Appends one particle: its state and properties, and a new row in every other column.
void append_particle(ParticleRows rows, std::uint64_t id, const Vec3& position,
                     const Vec3& velocity, const Vec3& angular_velocity, double radius,
                     double density, std::uint16_t material);

// Removes the rows whose flag is set, keeping the order of the others; bumps the version.
void remove_particle_rows(ParticleRows rows, const std::vector<char>& remove_flag);

// Puts row order[k] into row k of every column; bumps the version.
void permute_particle_rows(ParticleRows rows, const std::vector<std::uint32_t>& order);

} // namespace elbow
