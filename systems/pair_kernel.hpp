// SPDX-License-Identifier: MIT
// Particle-particle contacts for a block of neighbour-list entries at once, for either contact
// law (Hertz-Mindlin, Du et al. 2015, Table 1, or the linear spring-dashpot of
// systems/linear_spring_dashpot.hpp; contact_block_of<Model>), written branch-free over plain
// arrays so the compiler vectorises it. Entry k is the contact of particle i (the row's owner) with
// j; it gives the force and torque on i. The same law as contact_force + rolling_resistance /
// rolling_torque (a test keeps the two in agreement), with fewer square roots and
// divisions. Swapping i and j negates every intermediate exactly (the sums are grouped
// symmetrically), so the two entries of a pair are bitwise mirror images: F_ji = -F_ij.
#pragma once
#include "systems/hertz_mindlin.hpp"
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace elbow {

inline constexpr std::size_t pair_block = 64;

// Inputs and outputs of one block, structure of arrays (lane k = one pair).
struct PairBlock {
  // in: centre difference x_i - x_j, radii, masses, inertias, velocities, spins
  double dx[pair_block], dy[pair_block], dz[pair_block];
  double ra[pair_block], rb[pair_block], ma[pair_block], mb[pair_block];
  double ia[pair_block], ib[pair_block];
  double vx[pair_block], vy[pair_block], vz[pair_block];    // v_i - v_j
  double wax[pair_block], way[pair_block], waz[pair_block]; // w_i
  double wbx[pair_block], wby[pair_block], wbz[pair_block]; // w_j
  // in/out: tangential displacement delta_t (from i's side)
  double tx[pair_block], ty[pair_block], tz[pair_block];
  // out: overlap (-1 when apart), normal force, force and torque on i
  double overlap[pair_block], fn[pair_block];
  double fx[pair_block], fy[pair_block], fz[pair_block];
  double tix[pair_block], tiy[pair_block], tiz[pair_block];
};

// Lanes [begin, end) of a block, all of one material pair, for one law (docs/dem.md): the
// law decides only the normal spring force and the tangential spring and both dashpots.
template <ContactModel Model>
inline void contact_block_of(const PairConstants& c, double dt, std::size_t begin, std::size_t end,
                             PairBlock& b) {
  constexpr bool linear = Model == ContactModel::linear_spring_dashpot;
  const double youngs = c.effective_youngs, shear = c.effective_shear;
  const double damping = linear ? 2.0 * c.beta : damping_factor * c.beta;
  // sqrt(S_t m*) = sqrt(4 G*/E*) sqrt(S_n m*), and k_t = (4 G*/E*) k_n
  const double shear_ratio = youngs > 0.0 ? std::sqrt(4.0 * shear / youngs) : 0.0;
  const double stiffness_ratio = linear_law::tangential_ratio(c);
  const double mu = c.friction, mu_r = c.rolling_friction;
#pragma GCC ivdep
  for (std::size_t k = begin; k < end; ++k) {
    const double dist_sq = b.dx[k] * b.dx[k] + b.dy[k] * b.dy[k] + b.dz[k] * b.dz[k];
    const double reach = b.ra[k] + b.rb[k];
    const bool touching = dist_sq < reach * reach;
    const double dist = std::sqrt(dist_sq);
    const double inv_dist = dist > 0.0 ? 1.0 / dist : 0.0;
    const double ov = touching ? reach - dist : 0.0;
    // Unit normal from j to i ((0, 0, 1) for coincident centres).
    const double nx = b.dx[k] * inv_dist, ny = b.dy[k] * inv_dist;
    const double nz = dist > 0.0 ? b.dz[k] * inv_dist : 1.0;
    // Levers to the contact point: l_i = -(R_i - ov/2) n, l_j = (R_j - ov/2) n.
    const double la = -(b.ra[k] - 0.5 * ov), lb = b.rb[k] - 0.5 * ov;
    // v_rel = v_i + w_i x l_i - v_j - w_j x l_j; with l = s n: w x l = s (w x n).
    const double cax = b.way[k] * nz - b.waz[k] * ny, cay = b.waz[k] * nx - b.wax[k] * nz,
                 caz = b.wax[k] * ny - b.way[k] * nx;
    const double cbx = b.wby[k] * nz - b.wbz[k] * ny, cby = b.wbz[k] * nx - b.wbx[k] * nz,
                 cbz = b.wbx[k] * ny - b.wby[k] * nx;
    const double rx = b.vx[k] + (la * cax - lb * cbx), ry = b.vy[k] + (la * cay - lb * cby),
                 rz = b.vz[k] + (la * caz - lb * cbz);
    const double r_eff = b.ra[k] * b.rb[k] / reach;
    const double m_eff = b.ma[k] * b.mb[k] / (b.ma[k] + b.mb[k]);
    double sn, st, spring_n; // Hertz: S_n, S_t; linear: k_n, k_t
    if constexpr (linear) {
      sn = linear_law::normal_stiffness(c, m_eff, r_eff);
      st = stiffness_ratio * sn;
      spring_n = sn * ov;
    } else {
      const double sqrt_rd = std::sqrt(r_eff * ov);
      sn = 2.0 * youngs * sqrt_rd, st = 8.0 * shear * sqrt_rd;
      spring_n = 4.0 / 3.0 * youngs * sqrt_rd * ov;
    }
    const double vn = rx * nx + ry * ny + rz * nz;
    const double vtx = rx - vn * nx, vty = ry - vn * ny, vtz = rz - vn * nz;
    // Normal: (4/3) E* sqrt(R*) ov^1.5 + 2 sqrt(5/6) beta sqrt(S_n m*) v_n (not clamped);
    // linear: k_n ov + 2 beta sqrt(k_n m*) v_n.
    const double damp_n = damping * std::sqrt(sn * m_eff);
    const double f_n = touching ? spring_n + damp_n * vn : 0.0;
    // Tangential history: rotate into the tangent plane keeping its length, add v_t dt.
    const double stored_sq = b.tx[k] * b.tx[k] + b.ty[k] * b.ty[k] + b.tz[k] * b.tz[k];
    const double along = b.tx[k] * nx + b.ty[k] * ny + b.tz[k] * nz;
    double px = b.tx[k] - along * nx, py = b.ty[k] - along * ny, pz = b.tz[k] - along * nz;
    const double projected_sq = px * px + py * py + pz * pz;
    const double keep = projected_sq > 0.0 ? std::sqrt(stored_sq / projected_sq) : 1.0;
    px = px * keep + vtx * dt;
    py = py * keep + vty * dt;
    pz = pz * keep + vtz * dt;
    const double damp_t =
        linear ? damping * std::sqrt(st * m_eff) : damping * shear_ratio * std::sqrt(sn * m_eff);
    double ftx = -st * px + damp_t * vtx, fty = -st * py + damp_t * vty,
           ftz = -st * pz + damp_t * vtz;
    // Coulomb: scale to mu max(F_n, 0) (a tensile contact carries no friction) and reset
    // delta_t so that the spring alone gives it.
    const double compression = std::max(f_n, 0.0);
    const double cap = mu * compression;
    const double ft_sq = ftx * ftx + fty * fty + ftz * ftz;
    const bool slides = ft_sq > cap * cap;
    const double scale = slides ? cap / std::sqrt(ft_sq) : 1.0;
    ftx *= scale, fty *= scale, ftz *= scale;
    const double inv_st = st > 0.0 ? -1.0 / st : 0.0;
    px = slides ? ftx * inv_st : px;
    py = slides ? fty * inv_st : py;
    pz = slides ? ftz * inv_st : pz;
    // Rolling friction: constant torque -k R w_rel/|w_rel|, k capped to stop the spin in a step.
    const double wrx = b.wax[k] - b.wbx[k], wry = b.way[k] - b.wby[k], wrz = b.waz[k] - b.wbz[k];
    const double spin = std::sqrt(wrx * wrx + wry * wry + wrz * wrz);
    const double spin_per_torque = dt * (b.ra[k] / b.ia[k] + b.rb[k] / b.ib[k]);
    const double roll = std::min(mu_r * compression, spin / spin_per_torque);
    const double roll_per_spin = spin > 0.0 && mu_r != 0.0 ? roll / spin : 0.0;
    // Torque on i: l_i x F_t plus rolling.
    const double nfx = ny * ftz - nz * fty, nfy = nz * ftx - nx * ftz, nfz = nx * fty - ny * ftx;
    const double qa = -roll_per_spin * b.ra[k];
    b.overlap[k] = touching ? ov : -1.0;
    b.fn[k] = f_n;
    b.fx[k] = touching ? f_n * nx + ftx : 0.0;
    b.fy[k] = touching ? f_n * ny + fty : 0.0;
    b.fz[k] = touching ? f_n * nz + ftz : 0.0;
    b.tix[k] = touching ? la * nfx + qa * wrx : 0.0;
    b.tiy[k] = touching ? la * nfy + qa * wry : 0.0;
    b.tiz[k] = touching ? la * nfz + qa * wrz : 0.0;
    b.tx[k] = touching ? px : 0.0;
    b.ty[k] = touching ? py : 0.0;
    b.tz[k] = touching ? pz : 0.0;
  }
}

// The block for the pair's law.
inline void contact_block(const PairConstants& c, double dt, std::size_t begin, std::size_t end,
                          PairBlock& b) {
  if (c.model == ContactModel::linear_spring_dashpot)
    contact_block_of<ContactModel::linear_spring_dashpot>(c, dt, begin, end, b);
  else
    contact_block_of<ContactModel::hertz_mindlin>(c, dt, begin, end, b);
}

} // namespace elbow
