// SPDX-License-Identifier: MIT
// The per-particle registry (components/particle_rows.hpp): insertion, removal and
// reordering keep every per-particle column aligned with its particle, new rows get their
// column's new value, and a system taking ParticleRows is scheduled as a writer of every
// per-particle component.
#include "components/particle_rows.hpp"
#include "engine/core/scheduler.hpp"
#include <doctest/doctest.h>
#include <tuple>

using namespace elbow;

namespace {

// The per-particle components on their own (a World holds them the same way).
struct Bag {
  std::tuple<ParticleState, ParticleProperties, WallContacts, WallForces, ContactForces,
             FluidForces, ParticleGasState>
      parts;
  template <class T>
  T& get() {
    return std::get<T>(parts);
  }
};

// Marks every column of particle p with values derived from its id, so a row that moved
// without its particle shows.
void mark(Bag& b, std::size_t p) {
  const double id = double(b.get<ParticleProperties>().id[p]);
  auto& c = b.get<WallContacts>();
  for (std::size_t k = 0; k < WallContacts::slots; ++k) {
    const std::size_t s = p * WallContacts::slots + k;
    c.wall[s] = std::int16_t(id + k);
    c.side[s] = 1;
    c.tangential.set(s, Vec3(id, k, -id));
    c.normal_force[s] = id + 0.5 * k;
  }
  c.max_overlap[p] = -id;
  c.flags[p] = std::uint8_t(id);
  c.clearance[p] = 2 * id;
  c.clearance_origin.set(p, Vec3(id, id, id));
  b.get<WallForces>().force.set(p, Vec3(id, 0, 0));
  b.get<ContactForces>().torque.set(p, Vec3(0, id, 0));
  b.get<FluidForces>().force.set(p, Vec3(0, 0, id));
  auto& g = b.get<ParticleGasState>();
  g.pending_force.set(p, Vec3(-id, id, 0));
  g.eps_g[p] = 0.5 + 0.01 * id;
  g.evaluated[p] = 1;
}

// Every column of slot p carries the marks of particle `id`.
bool carries(Bag& b, std::size_t p, double id) {
  const auto& c = b.get<WallContacts>();
  bool ok = b.get<ParticleProperties>().id[p] == std::uint64_t(id);
  ok = ok && b.get<ParticleState>().position.get(p) == Vec3(id, 0, 0);
  ok = ok && b.get<ParticleProperties>().radius[p] == 1e-3 * (1 + id);
  for (std::size_t k = 0; k < WallContacts::slots; ++k) {
    const std::size_t s = p * WallContacts::slots + k;
    ok = ok && c.wall[s] == std::int16_t(id + k) && c.tangential.get(s) == Vec3(id, k, -id) &&
         c.normal_force[s] == id + 0.5 * k;
  }
  ok = ok && c.max_overlap[p] == -id && c.flags[p] == std::uint8_t(id) && c.clearance[p] == 2 * id;
  ok = ok && c.clearance_origin.get(p) == Vec3(id, id, id);
  ok = ok && b.get<WallForces>().force.get(p) == Vec3(id, 0, 0);
  ok = ok && b.get<ContactForces>().torque.get(p) == Vec3(0, id, 0);
  ok = ok && b.get<FluidForces>().force.get(p) == Vec3(0, 0, id);
  const auto& g = b.get<ParticleGasState>();
  ok = ok && g.pending_force.get(p) == Vec3(-id, id, 0) && g.eps_g[p] == 0.5 + 0.01 * id &&
       g.evaluated[p] == 1;
  return ok;
}

void system_changing_the_population(const DemClock&, ParticleRows, ParticleCounts&) {}

} // namespace

TEST_CASE("particle rows: append, remove and permute keep every per-particle column aligned") {
  Bag b;
  const ParticleRows rows = ParticleRows::from(b);
  for (std::uint64_t id = 0; id < 6; ++id)
    append_particle(rows, id, Vec3(double(id), 0, 0), Vec3::Zero(), Vec3::Zero(),
                    1e-3 * (1 + double(id)), 1000, 0);
  // New rows: every column sized, with the registry's new-row values.
  const auto& c = b.get<WallContacts>();
  CHECK(c.particles() == 6);
  CHECK(c.wall.size() == 6 * WallContacts::slots);
  CHECK(c.wall[5] == -1);
  CHECK(c.clearance[5] == -1.0);
  CHECK(c.max_overlap[5] == -1e300);
  CHECK(b.get<FluidForces>().force.size() == 6);
  CHECK(b.get<ContactForces>().torque.get(5) == Vec3::Zero());
  for (std::size_t p = 0; p < 6; ++p)
    mark(b, p);

  const std::uint64_t v0 = b.get<ParticleProperties>().version;
  remove_particle_rows(rows, {0, 1, 0, 1, 0, 0}); // ids 1 and 3 leave
  CHECK(b.get<ParticleProperties>().version == v0 + 1);
  REQUIRE(b.get<ParticleState>().size() == 4);
  const double kept[] = {0, 2, 4, 5};
  for (std::size_t p = 0; p < 4; ++p)
    CHECK(carries(b, p, kept[p]));

  permute_particle_rows(rows, {3, 1, 0, 2});
  CHECK(b.get<ParticleProperties>().version == v0 + 2);
  const double permuted[] = {5, 2, 0, 4};
  for (std::size_t p = 0; p < 4; ++p)
    CHECK(carries(b, p, permuted[p]));

  // A buffer left short (a force source that has not run since particles were added) is
  // padded with its new-row value before compaction, as if written with zero force.
  b.get<FluidForces>().force.clear();
  b.get<FluidForces>().torque.clear();
  remove_particle_rows(rows, {1, 0, 0, 0});
  CHECK(b.get<FluidForces>().force.size() == 3);
  CHECK(b.get<FluidForces>().force.get(0) == Vec3::Zero());
  CHECK(b.get<WallForces>().force.get(0) == Vec3(2, 0, 0));
}

TEST_CASE("a system taking ParticleRows writes every per-particle component") {
  const SystemNode node = system_node<&system_changing_the_population>("population");
  REQUIRE(node.access.size() == 1 + std::tuple_size_v<decltype(ParticleRows::parts)> + 1);
  CHECK_FALSE(node.access[0].write); // DemClock
  const std::size_t expected[] = {
      component_index<ParticleState>(),   component_index<ParticleProperties>(),
      component_index<WallContacts>(),    component_index<WallForces>(),
      component_index<ContactForces>(),   component_index<FluidForces>(),
      component_index<ParticleGasState>()};
  for (std::size_t k = 0; k < 7; ++k) {
    CHECK(node.access[1 + k].component == expected[k]);
    CHECK(node.access[1 + k].write);
  }
  CHECK(node.access[8].component == component_index<ParticleCounts>());
  // Two population changes are ordered (each writes what the other touches).
  std::vector<SystemNode> nodes = {node, system_node<&system_changing_the_population>("again")};
  CHECK(derive_dependencies(nodes)[1] == std::vector<std::size_t>{0});
}
