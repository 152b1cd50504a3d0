// SPDX-License-Identifier: MIT
// The Verlet neighbour list never misses a contact: after every step, every pair of
// particles that overlaps (found by brute force over all pairs) is in the list. Checked
// through rebuilds, additions of inserted particles and reorderings.
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <doctest/doctest.h>
#include <set>

using namespace elbow;

namespace {

// Overlapping pairs (by id) missing from the list.
std::size_t missing_pairs(const Simulation& sim) {
  const auto& state = sim.world().get<ParticleState>();
  const auto& props = sim.world().get<ParticleProperties>();
  const auto& list = sim.world().get<NeighbourList>();
  std::set<std::pair<std::uint64_t, std::uint64_t>> listed; // (owner id, partner id)
  for (std::size_t p = 0; p + 1 < list.offsets.size(); ++p)
    for (auto k = list.offsets[p]; k < list.offsets[p + 1]; ++k)
      listed.insert({props.id[p], list.partner_id[k]});
  std::size_t missing = 0;
  for (std::size_t p = 0; p < state.size(); ++p)
    for (std::size_t q = p + 1; q < state.size(); ++q) {
      const double reach = props.radius[p] + props.radius[q];
      if ((state.position.get(p) - state.position.get(q)).squaredNorm() >= reach * reach) continue;
      // Full list: the pair must be in both rows.
      missing += listed.count({props.id[p], props.id[q]}) == 0;
      missing += listed.count({props.id[q], props.id[p]}) == 0;
    }
  return missing;
}

// Entries whose mirror entry (the same pair in the partner's row) is missing, or differs:
// the two must hold the same overlap and exactly opposite tangential histories, bit for
// bit, since the contact kernel is antisymmetric (momentum is then conserved exactly).
std::size_t mirror_mismatches(const Simulation& sim) {
  const auto& props = sim.world().get<ParticleProperties>();
  const auto& list = sim.world().get<NeighbourList>();
  std::size_t bad = 0;
  for (std::size_t p = 0; p + 1 < list.offsets.size(); ++p)
    for (auto k = list.offsets[p]; k < list.offsets[p + 1]; ++k) {
      const std::uint32_t q = list.partner[k];
      bool found = false;
      for (auto m = list.offsets[q]; m < list.offsets[q + 1]; ++m) {
        if (list.partner[m] != p) continue;
        found = true;
        bad += list.overlap[m] != list.overlap[k];
        bad += list.tangential.get(m) != -list.tangential.get(k);
        bad += list.partner_id[k] != props.id[q] || list.partner_id[m] != props.id[p];
      }
      bad += !found;
    }
  return bad;
}

} // namespace

TEST_CASE("neighbour list: no overlapping pair is ever missing (pipe with inlet and outlet)") {
  // The short H-V pipe at 5x the paper's mass flux: particles are inserted every step
  // (added to the list without a rebuild), fly at 7 m/s, collide in the bend and pile up;
  // reordering every 50 steps forces rebuilds.
  Simulation sim(test::scene("tests/scenes/pipe_inlet.toml", {"dem.reorder_interval=50"}));
  std::size_t missing = 0, mismatched = 0, touching_steps = 0;
  for (int k = 0; k < 13000; ++k) { // 0.065 s: the first particles reach the outlet
    REQUIRE(sim.advance(1));
    if (k % 20 == 0) {
      missing += missing_pairs(sim);
      mismatched += mirror_mismatches(sim);
      touching_steps += sim.world().get<NeighbourList>().size() > 0;
    }
  }
  const auto& list = sim.world().get<NeighbourList>();
  CHECK(missing == 0);
  CHECK(mismatched == 0);
  CHECK(list.builds > 1);
  CHECK(list.extensions > 10); // inserted particles were added without a rebuild
  CHECK(touching_steps > 100);
}

TEST_CASE("neighbour list: kept through outlet removals (no rebuild), still complete") {
  // The same pipe run on until particles leave by the outlet, no reordering: a step that
  // removes particles and triggers no rebuild went through drop_removed_rows (the removed
  // rows and their partners' entries dropped, the slots renumbered). After each such step
  // no overlapping pair may be missing and every entry must have its exact mirror. That the
  // forces are bitwise those of a rebuild is checked on the shipped scenes (same output
  // files before and after).
  Simulation sim(test::scene("tests/scenes/pipe_inlet.toml",
                             {"dem.reorder_interval=0", "scene.duration=0.11"}));
  std::size_t kept = 0, missing = 0, mismatched = 0;
  const auto& counts = sim.world().get<ParticleCounts>();
  const auto& list = sim.world().get<NeighbourList>();
  for (int k = 0; k < 21500; ++k) {
    const std::uint64_t removed = counts.removed_outlet, builds = list.builds;
    REQUIRE(sim.advance(1));
    if (counts.removed_outlet == removed) continue;
    // removed at the end of step k; its list is taken over in step k + 1's broadphase, and
    // is current after step k + 1 unless that step removed particles as well
    const std::uint64_t removed_by_k = counts.removed_outlet;
    REQUIRE(sim.advance(1));
    if (list.builds != builds) continue; // a rebuild was due anyway (a particle moved on)
    if (counts.removed_outlet != removed_by_k) continue;
    ++kept;
    missing += missing_pairs(sim);
    mismatched += mirror_mismatches(sim);
  }
  MESSAGE(counts.removed_outlet, " particles left by the outlet; the list was kept through ", kept,
          " of the removals");
  CHECK(counts.removed_outlet > 50);
  CHECK(kept > 10);
  CHECK(missing == 0);
  CHECK(mismatched == 0);
}

TEST_CASE("neighbour list: no overlapping pair is ever missing (tiny skin, every step)") {
  // Two colliding spheres with a skin of 5 % of the radius: the list is rebuilt every few
  // steps through the whole collision; checked after every step.
  Simulation sim(test::scene("tests/scenes/two_spheres.toml", {"dem.skin_ratio=0.05"}));
  for (int k = 0; k < 4000; ++k) {
    REQUIRE(sim.advance(1));
    CHECK(missing_pairs(sim) == 0);
  }
}
