// SPDX-License-Identifier: MIT
// The wall shear of the law of the wall on a cut face (docs/gas.md, "Wall shear on cut
// cells"): one pure per-face kernel for the predictor and the loss breakdown.
#pragma once
#include "components/fluid_grid.hpp"
#include "systems/gas/wall_function.hpp"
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

} // namespace elbow::gas
