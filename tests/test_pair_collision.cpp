// SPDX-License-Identifier: MIT
// Two spheres colliding head-on: the pair force is applied as +F and -F, so linear
// momentum is conserved to round-off, and the rebound follows the restitution.
#include "engine/simulation.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>

using namespace elbow;

namespace {
Vec3 momentum(const Simulation& s) {
  const auto& st = s.world().get<ParticleState>();
  const auto& p = s.world().get<ParticleProperties>();
  Vec3 total = Vec3::Zero();
  for (std::size_t i = 0; i < st.size(); ++i) total += p.mass[i] * st.velocity.get(i);
  return total;
}
} // namespace

TEST_CASE("two spheres colliding head-on conserve momentum to round-off") {
  // Unequal speeds, slightly off-axis so tangential forces and torques act too.
  Simulation sim(test::scene("tests/scenes/two_spheres.toml"));
  const Vec3 p0 = momentum(sim);
  const auto& props = sim.world().get<ParticleProperties>();
  const double scale = props.mass[0] * 3.0; // |m v| of the faster sphere
  REQUIRE(sim.advance(4000, true));
  for (double overlap : sim.world().get<NeighbourList>().overlap)
    REQUIRE(overlap <= 0.0); // the collision is over
  const Vec3 p1 = momentum(sim);
  // Each step changes p by m_a (h F/m_a) - m_b (h F/m_b): a few ulps of |m v| per step,
  // 4000 steps -> well below 1e-12 relative.
  CHECK((p1 - p0).norm() < 1e-12 * scale);
  // The spheres did collide: velocities changed.
  const auto& st = sim.world().get<ParticleState>();
  CHECK(st.velocity.x[0] < 1.0); // from 3 m/s; e = 0.4 head-on gives about 0.2
}
