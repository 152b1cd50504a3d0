// SPDX-License-Identifier: MIT
// Per-particle data in one place: the registry of every component that holds one row per
// particle slot. Insertion, removal and reordering walk their declared columns
// (components/fields.hpp), so a new per-particle field is one line in its component (a new
// per-particle component: one entry in ParticleRows). Systems that change the population take
// ParticleRows, which the scheduler reads as a write of each listed component.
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

// The columns of each are declared in the component (components/fields.hpp):
// for_each_column(component, f) calls f(column, entries per particle, value of a new entry).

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
