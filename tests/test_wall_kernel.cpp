// SPDX-License-Identifier: MIT
// The vectorised wall kernel (systems/wall_kernel.hpp) against the scalar Hertz-Mindlin law it
// replaces in wall_contact (contact_force, rolling_resistance, rolling_torque), lane by lane and
// bit for bit: wall_contact's outputs stay byte-identical only if every lane is. Random
// contacts that stick, slide, pull apart (tensile damping), spin and do not, with and without
// rolling friction, and a history parallel to the normal (its projection is zero). And
// wall_contact with more touching walls than a block holds.
#include "components/materials.hpp"
#include "engine/run/simulation.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/wall_kernel.hpp"
#include "tests/support.hpp"
#include <cstdint>
#include <cstring>
#include <doctest/doctest.h>
#include <random>

using namespace elbow;

namespace {

PairConstants wall_pair(double shear_modulus, double rolling_friction) {
  Material m;
  m.density = 1123;
  m.shear_modulus = shear_modulus;
  m.poisson = 0.3;
  m.restitution = 0.4;
  m.friction = 0.3;
  m.rolling_friction = rolling_friction;
  return mix_materials(m, m);
}

bool same_bits(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof a);
  std::memcpy(&y, &b, sizeof b);
  return x == y;
}

struct Lane {
  PairConstants pc;
  double overlap, radius, mass, inertia;
  Vec3 normal, velocity, omega, delta_t;
};

} // namespace

TEST_CASE("wall kernel: every lane bitwise the scalar Hertz-Mindlin law with rolling friction") {
  const double dt = 5e-6;
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  std::size_t slid = 0, stuck = 0, tensile = 0, still = 0, parallel = 0;
  for (int round = 0; round < 400; ++round) {
    WallBlock b;
    Lane lane[wall_block];
    for (std::size_t k = 0; k < wall_block; ++k) {
      Lane& l = lane[k];
      l.pc = wall_pair(k % 3 == 0 ? 1e9 : 1e7, k % 5 == 0 ? 0.0 : 0.005);
      l.radius = 1e-3 + 2e-3 * pos(rng);
      l.overlap = l.radius * 1e-3 * (0.01 + pos(rng));
      l.mass = 1123.0 * 4.0 / 3.0 * 3.14159 * l.radius * l.radius * l.radius;
      l.inertia = 0.4 * l.mass * l.radius * l.radius;
      l.normal = Vec3(u(rng), u(rng), u(rng)).normalized();
      l.velocity = Vec3(u(rng), u(rng), u(rng)) * (k % 4 == 0 ? 0.01 : 3.0);
      l.omega = k % 7 == 0 ? Vec3(Vec3::Zero()) : Vec3(Vec3(u(rng), u(rng), u(rng)) * 200.0);
      l.delta_t = k % 11 == 0   ? Vec3(Vec3::Zero())
                  : k % 13 == 0 ? Vec3(l.normal * 1e-6) // along the normal: projects to zero
                                : Vec3(Vec3(u(rng), u(rng), u(rng)) * 1e-6 * pos(rng));
      const Vec3 lever = -(l.radius - l.overlap) * l.normal;
      const Vec3 contact_velocity = l.velocity + l.omega.cross(lever);
      b.overlap[k] = l.overlap;
      b.nx[k] = l.normal.x(), b.ny[k] = l.normal.y(), b.nz[k] = l.normal.z();
      b.lx[k] = lever.x(), b.ly[k] = lever.y(), b.lz[k] = lever.z();
      b.vx[k] = contact_velocity.x(), b.vy[k] = contact_velocity.y();
      b.vz[k] = contact_velocity.z();
      b.radius[k] = l.radius, b.mass[k] = l.mass;
      b.spin_per_torque[k] = dt * l.radius / l.inertia;
      b.wx[k] = l.omega.x(), b.wy[k] = l.omega.y(), b.wz[k] = l.omega.z();
      b.spin[k] = l.omega.norm();
      b.youngs[k] = l.pc.effective_youngs, b.shear[k] = l.pc.effective_shear;
      b.beta[k] = l.pc.beta, b.friction[k] = l.pc.friction;
      b.rolling_friction[k] = l.pc.rolling_friction;
      b.tx[k] = l.delta_t.x(), b.ty[k] = l.delta_t.y(), b.tz[k] = l.delta_t.z();
    }
    wall_contact_block(dt, wall_block, b);
    for (std::size_t k = 0; k < wall_block; ++k) {
      const Lane& l = lane[k];
      // wall_contact's scalar path (resolve_particle), the wall at rest: R* = R, m* = m
      const Vec3 lever = -(l.radius - l.overlap) * l.normal;
      const ContactGeometry g{l.overlap, l.normal, l.velocity + l.omega.cross(lever), l.radius,
                              l.mass};
      Vec3 delta_t = l.delta_t;
      const double before = l.delta_t.norm();
      parallel += before > 0.0 && (l.delta_t - l.delta_t.dot(l.normal) * l.normal).norm() == 0.0;
      const ContactForce f = contact_force(l.pc, g, delta_t, dt);
      const double spin = l.omega.norm();
      const double roll = rolling_resistance(l.pc.rolling_friction, f.normal_force, spin,
                                             dt * l.radius / l.inertia);
      const Vec3 torque = lever.cross(f.tangential) + rolling_torque(roll, l.radius, l.omega);
      const double cap = l.pc.friction * std::max(f.normal_force, 0.0);
      slid += f.tangential.norm() >= cap * (1 - 1e-12) && cap > 0;
      stuck += f.tangential.norm() < cap * (1 - 1e-12);
      tensile += f.normal_force < 0.0;
      still += spin == 0.0;
      const double want[] = {f.normal_force, f.force.x(), f.force.y(), f.force.z(), torque.x(),
                             torque.y(),     torque.z(),  delta_t.x(), delta_t.y(), delta_t.z()};
      const double got[] = {b.fn[k], b.fx[k], b.fy[k], b.fz[k], b.qx[k],
                            b.qy[k], b.qz[k], b.tx[k], b.ty[k], b.tz[k]};
      for (std::size_t q = 0; q < std::size(want); ++q)
        REQUIRE_MESSAGE(same_bits(want[q], got[q]), "round ", round, " lane ", k, " output ", q,
                        ": ", want[q], " against ", got[q]);
    }
  }
  // every branch of the scalar law was taken many times
  CHECK(slid > 1000);
  CHECK(stuck > 500);
  CHECK(tensile > 100);
  CHECK(still > 100);
  CHECK(parallel > 100);
}

TEST_CASE("wall contacts: a sphere through more walls than a block holds keeps the block's") {
  // 70 coincident floors under one resting sphere: a block holds 64 lanes, so the 6 beyond
  // it are dropped and counted, as are the 60 lanes past the 4 history slots (their force
  // kept): 66 overflows, and the force is that of 64 floors. Only coincident planes can do
  // this; the guard keeps the block from being written past its end.
  auto setup_force = [](int walls, std::uint64_t& overflow) {
    std::vector<std::string> keys = {"particle[0].position=[0.0, 0.0, 0.0019]",
                                     "particle[0].velocity=[0.0, 0.0, 0.0]"};
    std::string extra;
    for (int w = 1; w < walls; ++w)
      extra += "\n[[wall]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n";
    const std::string path = test::write_temp_file(
        "many_walls_" + std::to_string(walls) + ".toml",
        test::read_file(test::source_path("tests/scenes/sliding.toml")) + extra);
    Simulation sim(Params::load(path, keys));
    REQUIRE(sim.advance(0)); // the set-up contact pass only
    overflow = sim.world().get<WallContacts>().overflow;
    return sim.world().get<WallForces>().force.get(0);
  };
  std::uint64_t one_overflow = 0, many_overflow = 0;
  const Vec3 one = setup_force(1, one_overflow);
  const Vec3 many = setup_force(70, many_overflow);
  CHECK(one_overflow == 0);
  CHECK(many_overflow == 66);
  REQUIRE(one.z() > 0.0);
  // 64 equal terms summed in order: within 64 roundings of the product
  CHECK(many.z() == doctest::Approx(64.0 * one.z()).epsilon(1e-13));
  CHECK(many.x() == 0.0);
  CHECK(many.y() == 0.0);
}
