// SPDX-License-Identifier: MIT
// The wall shear of the law of the wall on a cut face (docs/gas.md, "Wall shear on cut
// cells"): one pure per-face kernel for the predictor and the loss breakdown.
#pragma once
#include "components/fluid_grid.hpp"
#include "systems/gas/wall_function.hpp"
#include <array>
#include <cstdint>
#include <vector>

namespace elbow::gas {

// Wall stress of the law of the wall on one a-face next to the wall, in finite-volume form
// (docs/gas.md): the tangential face velocity u_t, F_a = -c A (u_t)_a with c = u_tau^2 /
// (|u_t| h) per unit projected wall area A (in h^2, summed over the stencil's wall
// crossings). Returns c (m/s per m, i.e. 1/s per unit area); also in the viscous sublayer
// (linear law tau = mu u / y).
struct WallStress {
  double coefficient = 0; // c: u_tau^2 / (|u_t| h)
  Vec3 other{0, 0, 0};    // the face velocity's two tangential-axis components
  bool log_floor_bound = false;
};

// The face velocity's speed along the wall: U = (other with U_a = u_a at the face), less its
// part along the wall normal. `other`: the face velocity's two tangential-axis components
// (the advecting velocity).
inline double face_tangential_speed(const FluidGrid& grid, const Vec3Array& u, const Vec3& other,
                                    int a, std::size_t c, std::int32_t wl) {
  Vec3 U = other;
  U[a] = u.component(a)[c];
  const Vec3 nrm = grid.walls.normal.get(wl);
  return (U - U.dot(nrm) * nrm).norm();
}

// c = u_tau^2 / (|u_t| h), or the viscous nu / (y h) where the face is at rest.
inline double wall_stress_coefficient(double speed, double u_tau, double y, double nu, double h) {
  return speed > 0 ? u_tau * u_tau / (speed * h) : nu / (y * h);
}

inline WallStress face_wall_stress(const FluidGrid& grid, const Vec3Array& u, const Vec3& other,
                                   const std::vector<double>& u_tau, double nu, int a,
                                   std::size_t c, std::int32_t wl) {
  WallStress ws;
  ws.other = other;
  const double speed = face_tangential_speed(grid, u, other, a, c, wl);
  const double y = grid.walls.normal_distance[wl];
  const wall_law::FrictionVelocity fv = wall_law::friction_velocity(speed, y, nu, u_tau[c]);
  ws.log_floor_bound = fv.log_floor_bound;
  ws.coefficient = wall_stress_coefficient(speed, fv.u_tau, y, nu, grid.h);
  return ws;
}

// The two tangential-axis components of the a-face velocity of cell c (from the advecting
// velocity's averages), component a left 0: face_wall_stress's `other`.
inline Vec3 face_other_velocity(const std::array<Vec3Array, 2>& tangential, int a, std::size_t c) {
  Vec3 other = Vec3::Zero();
  other[(a + 1) % 3] = tangential[0].component(a)[c];
  other[(a + 2) % 3] = tangential[1].component(a)[c];
  return other;
}

// face_wall_stress's coefficient for each wall face of component a (active, with a wall link)
// among the cells [begin, end), in cell order, with the law inverted for all of them together
// (wall_law::friction_velocities: the same values bit for bit, tests/test_wall_function.cpp).
// At most wall_stress_batch cells; returns the number of coefficients written and adds the
// faces whose log law was floored to log_floor.
inline constexpr std::size_t wall_stress_batch = 512;
inline std::size_t face_wall_stress_coefficients(const FluidGrid& grid, const Vec3Array& u,
                                                 const std::array<Vec3Array, 2>& tangential,
                                                 const std::vector<double>& u_tau, double nu, int a,
                                                 std::size_t begin, std::size_t end,
                                                 double* coefficient, std::uint64_t& log_floor) {
  std::array<double, wall_stress_batch> speed, y, guess, face_u_tau;
  std::array<std::uint8_t, wall_stress_batch> floor_bound, log_law;
  std::size_t n = 0;
  for (std::size_t c = begin; c < end && n < wall_stress_batch; ++c) {
    const std::int32_t wl = grid.wall_link[a][c];
    if (!grid.active[a][c] || wl < 0) continue;
    speed[n] = face_tangential_speed(grid, u, face_other_velocity(tangential, a, c), a, c, wl);
    y[n] = grid.walls.normal_distance[wl];
    guess[n++] = u_tau[c];
  }
  wall_law::friction_velocities(n, speed.data(), y.data(), nu, guess.data(), face_u_tau.data(),
                                floor_bound.data(), log_law.data());
  for (std::size_t k = 0; k < n; ++k) {
    coefficient[k] = wall_stress_coefficient(speed[k], face_u_tau[k], y[k], nu, grid.h);
    log_floor += floor_bound[k];
  }
  return n;
}

} // namespace elbow::gas
