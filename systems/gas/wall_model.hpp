// SPDX-License-Identifier: MIT
// The wall layer's friction velocity (docs/coupling.md, "The wall layer"): u_tau at a wall
// point is the law of the wall inverted at the resolved gas velocity a fixed distance
// y_ref = 1.5 h off the wall along the wall normal, where whole cells carry the field (the 8
// cell centres round such a point lie at least ~0.6 h inside the fluid), never a sliver
// cell's. The particles take it from the face-interpolated velocity there
// (systems/coupling/interpolation.cpp); gas_friction_velocity below takes it from the
// cell-centre velocities, an independent interpolant the near-wall diagnostic checks them
// against. On a developed pipe flow both give the solver's own wall shear (the momentum
// balance) within 1.5 % (tests/test_near_wall.cpp).
#pragma once
#include "components/fluid_grid.hpp"
#include "components/vec3.hpp"
#include "systems/gas/grid_lookup.hpp"
#include "systems/gas/wall_function.hpp"
#include <cmath>
#include <cstdint>

namespace elbow::wall_model {

// y_ref in cell sizes: far enough that no cell below kMinVolumeFraction reaches the
// trilinear stencil of the reference point, near enough to stay in the log layer of a pipe
// (1.5 h = 0.3 R on the 5 mm grid of a 50 mm pipe).
inline constexpr double kReferenceCells = 1.5;
// Cells with a smaller fluid fraction never carry the reference velocity.
inline constexpr double kMinVolumeFraction = 0.5;

inline double reference_distance(const FluidGrid& g) {
  return kReferenceCells * g.h;
}

// The cell-centre velocity at x: trilinear over the 8 surrounding cell centres, those not
// stored or below kMinVolumeFraction left out and the weights renormalised. False when none
// is usable.
inline bool reference_velocity(const FluidGrid& g, const Vec3Array& uc, const Vec3& x, Vec3& out) {
  int lo[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double s = (x[a] - g.origin[a]) / g.h - 0.5;
    if (!(std::abs(s) < 1e9)) return false;
    const double fl = std::floor(s);
    lo[a] = int(fl);
    f[a] = s - fl;
  }
  double wsum = 0.0;
  Vec3 sum = Vec3::Zero();
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const int ii = grid_lookup::lattice_index(g, 0, lo[0] + i),
                  jj = grid_lookup::lattice_index(g, 1, lo[1] + j),
                  kk = grid_lookup::lattice_index(g, 2, lo[2] + k);
        if (ii < 0 || jj < 0 || kk < 0) continue;
        const std::int32_t q = grid_lookup::cell_at(g, ii, jj, kk);
        if (q < 0 || std::size_t(q) >= g.n_fluid || g.volume_fraction[q] < kMinVolumeFraction)
          continue;
        const double w = (i ? f[0] : 1 - f[0]) * (j ? f[1] : 1 - f[1]) * (k ? f[2] : 1 - f[2]);
        if (!(w > 0)) continue;
        wsum += w;
        sum += w * uc.get(std::size_t(q));
      }
  if (!(wsum > 0)) return false;
  out = sum / wsum;
  return true;
}

// The speed of the tangential part of the reference velocity at foot + y_ref n (foot a wall
// point, n its unit normal into the fluid); 0 when no cell carries the reference velocity.
inline double reference_tangential_speed(const FluidGrid& g, const Vec3Array& uc, const Vec3& foot,
                                         const Vec3& n) {
  Vec3 v;
  if (!reference_velocity(g, uc, foot + reference_distance(g) * n, v)) return 0.0;
  return (v - v.dot(n) * n).norm();
}

// u_tau of the gas at the wall point `foot` with unit normal n (into the fluid): the
// reference tangential speed through the law of the wall (0 without a reference velocity:
// the law gives 0 at zero speed).
inline double gas_friction_velocity(const FluidGrid& g, const Vec3Array& uc, const Vec3& foot,
                                    const Vec3& n, double nu) {
  return wall_law::converged_friction_velocity(reference_tangential_speed(g, uc, foot, n),
                                               reference_distance(g), nu);
}

} // namespace elbow::wall_model
