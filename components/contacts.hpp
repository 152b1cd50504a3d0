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

// Candidate particle pairs from the broadphase, i < j by slot, ordered by (i, j).
struct NeighbourPairs {
  std::vector<std::uint32_t> i, j;
  double cell_size = 0;
  std::size_t size() const { return i.size(); }
};

// Active particle-particle contacts, ordered by (i, j) slot. History is keyed by the
// particles' stable ids so it survives reordering and removal.
struct PairContacts {
  std::vector<std::uint32_t> i, j;          // slots, i < j
  std::vector<std::uint64_t> id_i, id_j;    // stable ids of i and j
  Vec3Array tangential;                     // delta_t, m
  std::vector<double> overlap;              // m
  std::vector<double> normal_force;         // N
  // Per-contact results, gathered per particle in a fixed order.
  Vec3Array force_on_i, torque_on_i, torque_on_j;
  // CSR lists of the contacts of each particle slot (built with the contact list).
  std::vector<std::uint32_t> particle_offsets, particle_contacts;
  std::size_t size() const { return i.size(); }
};

} // namespace elbow
