// SPDX-License-Identifier: MIT
// Contact components with their tangential-displacement history (structure of arrays).
#pragma once
#include "components/vec3.hpp"
#include <cstdint>
#include <vector>

namespace elbow {

// Particle-wall contacts: one history slot per (particle slot, wall surface), dense.
// Index: slot * wall_count + wall. The pipe is one wall surface, so a particle at a
// seam between two pieces keeps one continuous contact.
struct WallContacts {
  std::size_t wall_count = 0;
  Vec3Array tangential;           // accumulated tangential displacement delta_t, m
  std::vector<double> overlap;    // current overlap, m (0 = not touching)
  std::vector<double> normal_force; // current normal force incl. damping, N
  std::vector<double> side;       // side of the wall the centre is on (+1/-1), 0 = unknown
  std::vector<char> crossed;      // the centre changed side during this step (an escape)
  std::size_t index(std::size_t slot, std::size_t wall) const { return slot * wall_count + wall; }
  void resize(std::size_t particles) {
    const std::size_t n = particles * wall_count;
    tangential.resize(n);
    overlap.resize(n, 0.0);
    normal_force.resize(n, 0.0);
    side.resize(n, 0.0);
    crossed.resize(n, 0);
  }
};

// Verlet neighbour list with the contact history of each pair. Pairs closer than
// R_i + R_j + skin at the last build; valid until a particle has moved skin/2 or the
// population changed. Each pair is oriented by stable id (id_i < id_j), and each
// particle's entries are listed by partner id, so forces are gathered in an order that
// does not depend on storage slots (reordering leaves results bitwise unchanged).
struct NeighbourList {
  std::vector<std::uint32_t> i, j;       // slots
  std::vector<std::uint64_t> id_i, id_j; // stable ids, id_i < id_j
  Vec3Array tangential;                  // delta_t from i's side, m (0 when apart)
  std::vector<double> overlap;           // m (< 0: apart)
  std::vector<double> normal_force;      // N
  Vec3Array force_on_i, torque_on_i, torque_on_j;
  // CSR: entries of each particle slot, ordered by partner id.
  std::vector<std::uint32_t> particle_offsets, particle_entries;
  Vec3Array reference_position;          // positions at the last build
  std::uint64_t built_for_version = ~std::uint64_t(0);
  double skin = 0, cell_size = 0;
  std::uint64_t builds = 0;
  std::size_t touching = 0;              // pairs in contact this step
  std::size_t size() const { return i.size(); }
};

} // namespace elbow

namespace elbow {

// Keeps the wall-contact rows whose flag is 0 (flags per history entry).
void compact_wall_contacts(WallContacts& c, const std::vector<char>& entry_remove_flag);
// Puts particle slot order[k]'s rows into slot k.
void permute_wall_contacts(WallContacts& c, const std::vector<std::uint32_t>& order);

} // namespace elbow
