// SPDX-License-Identifier: MIT
// Contact components with their tangential-displacement history (structure of arrays).
#pragma once
#include "components/fields.hpp"
#include "components/vec3.hpp"
#include <cstdint>
#include <vector>

namespace elbow {

// Particle-wall contacts: a few history slots per particle (a particle touches at most
// three planes of a box corner, or the pipe once). Slot k of particle p is entry
// p * slots + k. The pipe is one wall surface, so a particle crossing a seam between two
// pieces keeps one continuous contact.
struct WallContacts {
  static constexpr std::size_t slots = 4;
  std::vector<std::int16_t> wall;   // wall surface of the slot, -1 = free
  std::vector<std::int8_t> side;    // side of the wall the centre is on (+1 / -1)
  Vec3Array tangential;             // accumulated tangential displacement delta_t, m
  std::vector<double> normal_force; // N, incl. damping
  // Per particle:
  // Largest signed overlap over all walls, m (< 0: apart; when the pipe query was skipped,
  // the pipe's term is minus the clearance of the last query).
  std::vector<double> max_overlap;
  std::vector<std::uint8_t> flags; // see below
  // Pipe clearance: the particle was `clearance` m clear of the pipe wall when at
  // `clearance_origin`; until it has moved that far it cannot touch it (no query needed).
  std::vector<double> clearance; // m, <= 0: unknown
  Vec3Array clearance_origin;

  std::uint64_t overflow = 0;                     // contacts beyond `slots` (ignored; reported)
  static constexpr std::uint8_t crossed_wall = 1; // centre changed side of a wall this step
  static constexpr std::uint8_t outside_pipe = 2; // outside the pipe by more than the radius
  static constexpr std::uint8_t pipe_query_skipped = 4; // inside its clearance: no query
  static constexpr std::uint8_t pipe_impact = 8;        // a contact with the pipe began this step

  // Rows are added, removed and reordered with the particles (components/particle_rows.hpp,
  // which also holds the value of a new row).
  std::size_t particles() const { return max_overlap.size(); }
  static constexpr std::string_view component_name = "WallContacts";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{column("wall", &WallContacts::wall, slots, std::int16_t(-1)),
                      column("side", &WallContacts::side, slots, std::int8_t(0)),
                      column("tangential", &WallContacts::tangential, slots, 0.0),
                      column("normal_force", &WallContacts::normal_force, slots, 0.0),
                      column("max_overlap", &WallContacts::max_overlap, 1, -1e300),
                      column("flags", &WallContacts::flags, 1, std::uint8_t(0)),
                      column("clearance", &WallContacts::clearance, 1, -1.0),
                      column("clearance_origin", &WallContacts::clearance_origin, 1, 0.0),
                      field("overflow", &WallContacts::overflow)};
  }
};

// Verlet neighbour list with the contact history of each pair, stored as a full list: each
// pair appears in the rows of both particles (CSR by slot), so each particle sums its own
// contact forces with no scatter. Each particle p gets an allowance a_p (how far it may
// move before the list must be rebuilt, larger for fast particles); a pair is listed when
// its gap is below a_p + a_q, so no contact can be missed until some particle has moved its
// allowance. A row is ordered by partner id, so forces are summed in an order that does not
// depend on storage slots (reordering leaves results bitwise unchanged). The two entries of
// a pair evolve as exact mirror images (the kernel is antisymmetric bit for bit).
struct NeighbourList {
  std::vector<std::uint32_t> offsets;    // row of slot p: entries [offsets[p], offsets[p+1])
  std::vector<std::uint32_t> partner;    // partner slot
  std::vector<std::uint64_t> partner_id; // partner's stable id
  std::vector<std::uint64_t> row_id;     // id of each row's owner (when the rows were made)
  Vec3Array tangential;                  // delta_t from the row owner's side, m (0 when apart)
  std::vector<double> overlap;           // m (< 0: apart)
  Vec3Array reference_position;          // positions at the last build
  std::vector<double> allowance;         // a_p, m
  std::uint64_t built_for_version = ~std::uint64_t(0);
  std::uint64_t builds = 0, extensions = 0; // full rebuilds; additions of inserted particles
  // Of the last contact pass, over touching pairs: the largest overlap / smaller radius and
  // how many pairs exceed dem.overlap_warning (each pair counted once).
  double max_overlap_ratio = 0;
  std::uint64_t overlaps_over_limit = 0;
  std::uint64_t touching_entries = 0;                 // entries in contact at the last pass
  std::size_t size() const { return partner.size(); } // entries (2 per pair)
  std::size_t pairs() const { return partner.size() / 2; }

  // Work buffers of the build, kept only to reuse their memory (no state between steps).
  struct Scratch {
    std::vector<std::uint64_t> key, key_tmp;
    std::vector<std::uint32_t> order, order_tmp;
    std::vector<double> x, y, z, reach; // in cell order
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found;
    std::vector<std::uint32_t> fill;
    // The next rows, built here and swapped in.
    std::vector<std::uint32_t> offsets, partner;
    std::vector<std::uint64_t> partner_id;
    Vec3Array tangential;
    std::vector<double> overlap;
  } scratch;
  static constexpr std::string_view component_name = "NeighbourList";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("offsets", &NeighbourList::offsets),
                      field("partner", &NeighbourList::partner),
                      field("partner_id", &NeighbourList::partner_id),
                      field("row_id", &NeighbourList::row_id),
                      field("tangential", &NeighbourList::tangential),
                      field("overlap", &NeighbourList::overlap),
                      field("reference_position", &NeighbourList::reference_position),
                      field("allowance", &NeighbourList::allowance),
                      field("built_for_version", &NeighbourList::built_for_version),
                      field("builds", &NeighbourList::builds),
                      field("extensions", &NeighbourList::extensions),
                      field("max_overlap_ratio", &NeighbourList::max_overlap_ratio),
                      field("overlaps_over_limit", &NeighbourList::overlaps_over_limit),
                      field("touching_entries", &NeighbourList::touching_entries)};
  }
};

} // namespace elbow
