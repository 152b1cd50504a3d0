// SPDX-License-Identifier: MIT
// Two spheres colliding head-on: the pair force is applied as +F and -F, so linear
// momentum is conserved to round-off, and the rebound follows the restitution.
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>

using namespace elbow;

namespace {
Vec3 momentum(const Simulation& s) {
  const auto& st = s.world().get<ParticleState>();
  const auto& p = s.world().get<ParticleProperties>();
  Vec3 total = Vec3::Zero();
  for (std::size_t i = 0; i < st.size(); ++i)
    total += p.mass[i] * st.velocity.get(i);
  return total;
}
} // namespace

TEST_CASE("two spheres colliding head-on conserve momentum to round-off") {
  // Unequal speeds, slightly off-axis so tangential forces and torques act too.
  Simulation sim(test::scene("tests/scenes/two_spheres.toml"));
  const Vec3 p0 = momentum(sim);
  const auto& props = sim.world().get<ParticleProperties>();
  const double scale = props.mass[0] * 3.0; // |m v| of the faster sphere
  REQUIRE(sim.advance(4000));
  for (double overlap : sim.world().get<NeighbourList>().overlap)
    REQUIRE(overlap <= 0.0); // the collision is over
  const Vec3 p1 = momentum(sim);
  // Each step changes p by m_a (h F/m_a) - m_b (h F/m_b): a few ulps of |m v| per step,
  // 4000 steps -> well below 1e-12 relative.
  CHECK((p1 - p0).norm() < 1e-12 * scale);
  // The spheres did collide: velocities changed (the restitution itself is asserted on the
  // head-on case below, where no tangential force mixes in).
  const auto& st = sim.world().get<ParticleState>();
  CHECK(st.velocity.x[0] < 1.0); // from 3 m/s; e = 0.4 head-on gives about 0.2
}

TEST_CASE("a head-on collision rebounds with the restitution of the contact law") {
  // The same spheres exactly on one axis, no spin: only the normal force acts, so the
  // relative normal speed after the contact is e times the one before (e = 0.4 in the
  // scene; the EDEM-style damping of the unclamped Hertz force gives e exactly in the
  // continuous model, docs/dem.md). Measured 0.39994: the time discretisation costs 1.6e-4
  // of e at dt = 1e-7 s, and the tolerance, 1e-3, is six times that; a damping factor off by
  // 10 % moves e by ~0.04.
  Simulation sim(test::scene(
      "tests/scenes/two_spheres.toml",
      {"particle[1].position=[0.0021, 0.0, 0.0]", "particle[0].angular_velocity=[0.0, 0.0, 0.0]"}));
  const auto& st = sim.world().get<ParticleState>();
  const double before = st.velocity.x[0] - st.velocity.x[1]; // 4 m/s, approaching
  REQUIRE(sim.advance(4000));
  for (double overlap : sim.world().get<NeighbourList>().overlap)
    REQUIRE(overlap <= 0.0);                                // the collision is over
  const double after = st.velocity.x[1] - st.velocity.x[0]; // separating
  CHECK(after / before == doctest::Approx(0.4).epsilon(1e-3));
  CHECK(st.velocity.y[0] == 0.0); // nothing off the axis
  CHECK(st.angular_velocity.z[0] == 0.0);
}
