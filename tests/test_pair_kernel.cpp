// SPDX-License-Identifier: MIT
// The vectorised pair kernel (systems/pair_kernel.hpp) against the scalar Hertz-Mindlin
// kernel the wall contacts use (contact_force + rolling friction), on random contacts
// that stick, slide and spin; and its exact antisymmetry (the (j, i) entry is the negated
// (i, j) one, bit for bit), on which the full neighbour list relies.
#include "components/materials.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/pair_kernel.hpp"
#include <doctest/doctest.h>
#include <random>

using namespace elbow;

namespace {

PairConstants paper_pair() {
  Material m;
  m.density = 1000;
  m.shear_modulus = 1e7;
  m.poisson = 0.3;
  m.restitution = 0.4;
  m.friction = 0.3;
  m.rolling_friction = 0.005;
  return mix_materials(m, m);
}

struct Reference {
  Vec3 force, torque_i, delta_t;
  double overlap, normal_force;
};

// The contact as the scalar kernel computes it (the law of Du et al. 2015, Table 1).
Reference scalar_contact(const PairConstants& c, const PairBlock& b, std::size_t k, double dt) {
  const Vec3 d(b.dx[k], b.dy[k], b.dz[k]);
  const double dist = d.norm(), overlap = b.ra[k] + b.rb[k] - dist;
  const Vec3 n = d / dist;
  const Vec3 lever_i = -(b.ra[k] - 0.5 * overlap) * n, lever_j = (b.rb[k] - 0.5 * overlap) * n;
  const Vec3 wi(b.wax[k], b.way[k], b.waz[k]), wj(b.wbx[k], b.wby[k], b.wbz[k]);
  const Vec3 v_rel = Vec3(b.vx[k], b.vy[k], b.vz[k]) + wi.cross(lever_i) - wj.cross(lever_j);
  const double r_eff = b.ra[k] * b.rb[k] / (b.ra[k] + b.rb[k]);
  const double m_eff = b.ma[k] * b.mb[k] / (b.ma[k] + b.mb[k]);
  Vec3 delta_t(b.tx[k], b.ty[k], b.tz[k]);
  const ContactForce f = contact_force(c, {overlap, n, v_rel, r_eff, m_eff}, delta_t, dt);
  const Vec3 w_rel = wi - wj;
  const double roll = rolling_resistance(c.rolling_friction, f.normal_force, w_rel.norm(),
                                         dt * (b.ra[k] / b.ia[k] + b.rb[k] / b.ib[k]));
  return {f.force, lever_i.cross(f.tangential) + rolling_torque(roll, b.ra[k], w_rel), delta_t,
          overlap, f.normal_force};
}

void random_block(std::mt19937_64& rng, PairBlock& b) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.6e-3, 1.6e-3);
  for (std::size_t k = 0; k < pair_block; ++k) {
    b.ra[k] = r(rng), b.rb[k] = r(rng);
    const double reach = b.ra[k] + b.rb[k];
    Vec3 dir(u(rng), u(rng), u(rng));
    dir.normalize();
    // Lanes 0-47 overlap (up to 5 % of the reach), the rest are just apart.
    const double dist = k < 48 ? reach * (1.0 - 0.05 * (0.5 + 0.5 * u(rng))) : reach * 1.001;
    b.dx[k] = dist * dir.x(), b.dy[k] = dist * dir.y(), b.dz[k] = dist * dir.z();
    b.ma[k] = 1000.0 * 4.18879 * std::pow(b.ra[k], 3);
    b.mb[k] = 1000.0 * 4.18879 * std::pow(b.rb[k], 3);
    b.ia[k] = 0.4 * b.ma[k] * b.ra[k] * b.ra[k];
    b.ib[k] = 0.4 * b.mb[k] * b.rb[k] * b.rb[k];
    b.vx[k] = 2 * u(rng), b.vy[k] = 2 * u(rng), b.vz[k] = 2 * u(rng);
    b.wax[k] = 500 * u(rng), b.way[k] = 500 * u(rng), b.waz[k] = 500 * u(rng);
    b.wbx[k] = 500 * u(rng), b.wby[k] = 500 * u(rng), b.wbz[k] = 500 * u(rng);
    // Histories from none to well past the Coulomb limit (sliding lanes).
    const double t = k % 3 == 0 ? 0.0 : 1e-5 * (k % 3) * (k % 5);
    b.tx[k] = t * u(rng), b.ty[k] = t * u(rng), b.tz[k] = t * u(rng);
  }
}

double relative(const Vec3& a, const Vec3& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

} // namespace

TEST_CASE("pair kernel: the same contact law as the scalar kernel, for each law") {
  // Both evaluate the same formulas in a different order (fewer roots and divisions in the
  // block form), so they agree to rounding: 1e-10 relative leaves room for the few
  // cancellations (e.g. rotating a history that is almost normal) and would catch any
  // wrong term, which changes forces at the 1e-3 level or more. Hertz-Mindlin and the
  // linear spring-dashpot (its stiffness at 5 m/s).
  for (const ContactModel model :
       {ContactModel::hertz_mindlin, ContactModel::linear_spring_dashpot}) {
    CAPTURE(int(model));
    PairConstants c = paper_pair();
    c.model = model;
    c.characteristic_speed = 5.0;
    const double dt = 5e-6;
    std::mt19937_64 rng(7);
    std::size_t sliding = 0, spinning = 0, tensile = 0;
    for (int trial = 0; trial < 50; ++trial) {
      PairBlock b;
      random_block(rng, b);
      PairBlock in = b;
      contact_block(c, dt, 0, pair_block, b);
      for (std::size_t k = 0; k < pair_block; ++k) {
        if (k >= 48) { // apart: no force, history cleared
          CHECK(b.overlap[k] == -1.0);
          CHECK(Vec3(b.fx[k], b.fy[k], b.fz[k]) == Vec3::Zero());
          CHECK(Vec3(b.tx[k], b.ty[k], b.tz[k]) == Vec3::Zero());
          continue;
        }
        const Reference ref = scalar_contact(c, in, k, dt);
        CHECK(b.overlap[k] == doctest::Approx(ref.overlap).epsilon(1e-12));
        CHECK(b.fn[k] == doctest::Approx(ref.normal_force).epsilon(1e-10));
        CHECK(relative(Vec3(b.fx[k], b.fy[k], b.fz[k]), ref.force) < 1e-10);
        CHECK(relative(Vec3(b.tix[k], b.tiy[k], b.tiz[k]), ref.torque_i) < 1e-10);
        CHECK(relative(Vec3(b.tx[k], b.ty[k], b.tz[k]), ref.delta_t) < 1e-10);
        const Vec3 ft = Vec3(b.fx[k], b.fy[k], b.fz[k]) -
                        b.fn[k] * Vec3(in.dx[k], in.dy[k], in.dz[k]).normalized();
        sliding += b.fn[k] > 0.0 && ft.norm() >= c.friction * b.fn[k] * (1 - 1e-9);
        tensile += b.fn[k] < 0.0; // no friction at all: the cap is mu max(F_n, 0)
        spinning +=
            Vec3(in.wax[k] - in.wbx[k], in.way[k] - in.wby[k], in.waz[k] - in.wbz[k]).norm() > 0;
      }
    }
    CHECK(sliding > 100);  // the Coulomb branch was exercised
    CHECK(spinning > 100); // and rolling friction (relative spin)
    CHECK(tensile > 100);  // and contacts in tension (separating faster than the spring pushes)
  }
}

TEST_CASE("pair kernel: the (j, i) entry is the exact mirror of the (i, j) entry") {
  const PairConstants c = paper_pair();
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    PairBlock ij;
    random_block(rng, ij);
    PairBlock ji = ij;
    for (std::size_t k = 0; k < pair_block; ++k) {
      ji.dx[k] = -ij.dx[k], ji.dy[k] = -ij.dy[k], ji.dz[k] = -ij.dz[k];
      std::swap(ji.ra[k], ji.rb[k]);
      std::swap(ji.ma[k], ji.mb[k]);
      std::swap(ji.ia[k], ji.ib[k]);
      ji.vx[k] = -ij.vx[k], ji.vy[k] = -ij.vy[k], ji.vz[k] = -ij.vz[k];
      std::swap(ji.wax[k], ji.wbx[k]);
      std::swap(ji.way[k], ji.wby[k]);
      std::swap(ji.waz[k], ji.wbz[k]);
      ji.tx[k] = -ij.tx[k], ji.ty[k] = -ij.ty[k], ji.tz[k] = -ij.tz[k];
    }
    contact_block(c, 5e-6, 0, pair_block, ij);
    contact_block(c, 5e-6, 0, pair_block, ji);
    std::size_t mismatches = 0;
    for (std::size_t k = 0; k < pair_block; ++k) {
      mismatches += ji.overlap[k] != ij.overlap[k] || ji.fn[k] != ij.fn[k];
      mismatches += ji.fx[k] != -ij.fx[k] || ji.fy[k] != -ij.fy[k] || ji.fz[k] != -ij.fz[k];
      mismatches += ji.tx[k] != -ij.tx[k] || ji.ty[k] != -ij.ty[k] || ji.tz[k] != -ij.tz[k];
    }
    CHECK(mismatches == 0);
  }
}
