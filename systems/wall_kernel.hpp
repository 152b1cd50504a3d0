// SPDX-License-Identifier: MIT
// Particle-wall contacts of the Hertz-Mindlin law (Du et al. 2015, Table 1) for a block of
// touching contacts at once, written branch-free over plain arrays so that the compiler
// vectorises the square roots and divisions across contacts. Lane k is one contact of a
// particle with a wall (the wall at rest, of infinite mass and radius). It is the scalar law
// of systems/hertz_mindlin.hpp (contact_force, rolling_resistance, rolling_torque) operation
// for operation, the branches turned into selects, so every lane is bitwise the scalar result
// (tests/test_wall_kernel.cpp compares them bit for bit).
#pragma once
#include "systems/hertz_mindlin.hpp"
#include <cmath>
#include <cstddef>

namespace elbow {

inline constexpr std::size_t wall_block = 64;

// Inputs and outputs of one block, structure of arrays (lane k = one contact).
struct WallBlock {
  // in: the contact (overlap > 0, unit normal from the wall towards the centre, lever from the
  // centre to the contact point, velocity of the contact point), the particle (radius, mass,
  // spin w and |w|, dt R / I) and the pair's constants
  double overlap[wall_block], nx[wall_block], ny[wall_block], nz[wall_block];
  double lx[wall_block], ly[wall_block], lz[wall_block];
  double vx[wall_block], vy[wall_block], vz[wall_block];
  double radius[wall_block], mass[wall_block], spin_per_torque[wall_block];
  double wx[wall_block], wy[wall_block], wz[wall_block], spin[wall_block];
  double youngs[wall_block], shear[wall_block], beta[wall_block];
  double friction[wall_block], rolling_friction[wall_block];
  // in/out: tangential displacement delta_t
  double tx[wall_block], ty[wall_block], tz[wall_block];
  // out: normal force, force and torque on the particle
  double fn[wall_block];
  double fx[wall_block], fy[wall_block], fz[wall_block];
  double qx[wall_block], qy[wall_block], qz[wall_block];
};

// Lanes [0, count) of a block.
inline void wall_contact_block(double dt, std::size_t count, WallBlock& b) {
#pragma GCC ivdep
  for (std::size_t k = 0; k < count; ++k) {
    const double nx = b.nx[k], ny = b.ny[k], nz = b.nz[k];
    // contact_coefficients: S_n, S_t and the dashpots from sqrt(R* delta), R* = R, m* = m
    const double sqrt_rd = std::sqrt(b.radius[k] * b.overlap[k]);
    const double normal_stiffness = 2.0 * b.youngs[k] * sqrt_rd;
    const double tangential_stiffness = 8.0 * b.shear[k] * sqrt_rd;
    const double spring_n = 4.0 / 3.0 * b.youngs[k] * sqrt_rd * b.overlap[k];
    const double damp_n = damping_factor * b.beta[k] * std::sqrt(normal_stiffness * b.mass[k]);
    const double damp_t = damping_factor * b.beta[k] * std::sqrt(tangential_stiffness * b.mass[k]);
    // contact_force
    const double vn = b.vx[k] * nx + b.vy[k] * ny + b.vz[k] * nz;
    const double vtx = b.vx[k] - vn * nx, vty = b.vy[k] - vn * ny, vtz = b.vz[k] - vn * nz;
    const double fn = spring_n + damp_n * vn;
    double tx = b.tx[k], ty = b.ty[k], tz = b.tz[k];
    const double stored = std::sqrt(tx * tx + ty * ty + tz * tz);
    const double along = tx * nx + ty * ny + tz * nz;
    tx = tx - along * nx, ty = ty - along * ny, tz = tz - along * nz;
    const double projected = std::sqrt(tx * tx + ty * ty + tz * tz);
    const double keep = projected > 0.0 ? stored / projected : 1.0; // x 1 is exact
    tx = tx * keep + vtx * dt;
    ty = ty * keep + vty * dt;
    tz = tz * keep + vtz * dt;
    double ftx = -tangential_stiffness * tx + damp_t * vtx;
    double fty = -tangential_stiffness * ty + damp_t * vty;
    double ftz = -tangential_stiffness * tz + damp_t * vtz;
    const double compression = fn < 0.0 ? 0.0 : fn; // std::max(fn, 0.0)
    const double cap = b.friction[k] * compression;
    const double ft_norm = std::sqrt(ftx * ftx + fty * fty + ftz * ftz);
    const bool slides = ft_norm > cap;
    const double scale = ft_norm > 0.0 ? cap / ft_norm : 0.0;
    ftx = slides ? ftx * scale : ftx;
    fty = slides ? fty * scale : fty;
    ftz = slides ? ftz * scale : ftz;
    const bool stiff = tangential_stiffness > 0.0;
    b.tx[k] = slides ? (stiff ? -ftx / tangential_stiffness : 0.0) : tx;
    b.ty[k] = slides ? (stiff ? -fty / tangential_stiffness : 0.0) : ty;
    b.tz[k] = slides ? (stiff ? -ftz / tangential_stiffness : 0.0) : tz;
    b.fn[k] = fn;
    b.fx[k] = fn * nx + ftx;
    b.fy[k] = fn * ny + fty;
    b.fz[k] = fn * nz + ftz;
    // rolling_resistance and rolling_torque (|w| is the particle's spin)
    const double mu_r = b.rolling_friction[k], spin = b.spin[k];
    const double resist = mu_r * compression, stop = spin / b.spin_per_torque[k];
    const double roll_k = mu_r == 0.0 || spin == 0.0 ? 0.0 : (stop < resist ? stop : resist);
    const bool rolls = !(spin == 0.0 || roll_k == 0.0);
    const double per_spin = -roll_k * b.radius[k] / spin;
    const double rx = rolls ? per_spin * b.wx[k] : 0.0, ry = rolls ? per_spin * b.wy[k] : 0.0,
                 rz = rolls ? per_spin * b.wz[k] : 0.0;
    // torque: lever x F_t plus the rolling torque
    const double lx = b.lx[k], ly = b.ly[k], lz = b.lz[k];
    b.qx[k] = (ly * ftz - lz * fty) + rx;
    b.qy[k] = (lz * ftx - lx * ftz) + ry;
    b.qz[k] = (lx * fty - ly * ftx) + rz;
  }
}

} // namespace elbow
