// SPDX-License-Identifier: MIT
// The task graph is derived from the systems' signatures and holds only what the
// scene needs.
#include "engine/simulation.hpp"
#include "tests/support.hpp"
#include <doctest/doctest.h>

using namespace elbow;

namespace {
void write_a(ParticleState&) {}
void read_a_write_b(const ParticleState&, WallForces&) {}
void read_a_write_c(const ParticleState&, ContactForces&) {}
void read_bc_write_a(const WallForces&, const ContactForces&, ParticleState&) {}

std::vector<std::string> names(const Stage& s) {
  std::vector<std::string> out;
  for (const auto& n : s.nodes()) out.push_back(n.name);
  return out;
}
} // namespace

TEST_CASE("dependencies follow reads and writes: two readers run concurrently") {
  std::vector<SystemNode> nodes = {system_node<&write_a>("a"), system_node<&read_a_write_b>("b"),
                                   system_node<&read_a_write_c>("c"),
                                   system_node<&read_bc_write_a>("d")};
  CHECK(nodes[1].access.size() == 2);
  CHECK_FALSE(nodes[1].access[0].write);
  CHECK(nodes[1].access[1].write);
  const auto deps = derive_dependencies(nodes);
  CHECK(deps[0].empty());
  CHECK(deps[1] == std::vector<std::size_t>{0});
  CHECK(deps[2] == std::vector<std::size_t>{0}); // b and c are independent
  CHECK(deps[3] == std::vector<std::size_t>{1, 2}); // a -> d is implied through b and c
}

TEST_CASE("a single-particle scene schedules no broadphase; two particles do") {
  Simulation one(test::scene("scenes/wall_impact.toml"));
  const auto n1 = names(one.step_stage());
  CHECK(std::find(n1.begin(), n1.end(), "broadphase") == n1.end());
  CHECK(std::find(n1.begin(), n1.end(), "wall_contact") != n1.end());
  Simulation two(test::scene("tests/scenes/two_spheres.toml"));
  const auto n2 = names(two.step_stage());
  CHECK(std::find(n2.begin(), n2.end(), "broadphase") != n2.end());
  CHECK(std::find(n2.begin(), n2.end(), "wall_contact") == n2.end()); // no walls
  CHECK(std::find(n2.begin(), n2.end(), "impact_monitor") == n2.end());
  Simulation off(test::scene("tests/scenes/two_spheres.toml", {"dem.pair_contacts=false"}));
  const auto n3 = names(off.step_stage());
  CHECK(std::find(n3.begin(), n3.end(), "broadphase") == n3.end());
}

TEST_CASE("the flow graph and the sequential order give identical results") {
  Simulation a(test::scene("tests/scenes/two_spheres.toml"));
  Simulation b(test::scene("tests/scenes/two_spheres.toml"));
  REQUIRE(a.advance(3000, false));
  REQUIRE(b.advance(3000, true));
  const auto& sa = a.world().get<ParticleState>();
  const auto& sb = b.world().get<ParticleState>();
  CHECK(sa.position.x == sb.position.x);
  CHECK(sa.velocity.y == sb.velocity.y);
  CHECK(sa.angular_velocity.z == sb.angular_velocity.z);
}
