// SPDX-License-Identifier: MIT
// Small pure kernels shared by the gas systems: face values, cell divergence and the
// 1D flux-limited convection update. Each works on one face or cell of the MAC grid.
#pragma once
#include "components/fluid_grid.hpp"
#include "components/vec3.hpp"
#include <cstdint>
#include <vector>

namespace elbow::gas {

// Gas volume fraction on the face between cells c and m (mean of the two; the simplified
// model has eps = 1 everywhere).
inline double face_eps(bool traditional, const std::vector<double>& eps, std::int32_t c,
                       std::int32_t m) {
  return traditional ? 0.5 * (eps[c] + eps[m]) : 1.0;
}

// Net eps-weighted volume outflow of fluid cell i through its open faces, per h^2 (the
// discrete divergence times the cell volume over h^2).
inline double cell_net_outflow(const FluidGrid& grid, const Vec3Array& u, bool traditional,
                               const std::vector<double>& eps, std::size_t i) {
  double div = 0;
  for (int a = 0; a < 3; ++a) {
    const double* ua = u.component(a);
    if (FaceKind(grid.face[a][i]) != FaceKind::closed)
      div -= grid.open[a][i] *
             face_eps(traditional, eps, std::int32_t(i), grid.nb[dir_minus(a)][i]) * ua[i];
    const std::int32_t p = grid.nb[dir_plus(a)][i];
    if (p >= 0 && FaceKind(grid.face[a][p]) != FaceKind::closed)
      div += grid.open[a][p] * face_eps(traditional, eps, std::int32_t(i), p) * ua[p];
  }
  return div;
}

// Mean of the four ta-axis face velocities around the a-face of cell c (faces of c, c+ta,
// c-a and c-a+ta): the tangential velocity component ta at that face.
inline double tangential_average(const FluidGrid& grid, const Vec3Array& u, int a, int ta,
                                 std::size_t c) {
  const double* ut = u.component(ta);
  const std::int32_t m = grid.nb[dir_minus(a)][c];
  double sum = ut[c];
  const std::int32_t cp = grid.nb[dir_plus(ta)][c];
  if (cp >= 0) sum += ut[cp];
  if (m >= 0) {
    sum += ut[m];
    const std::int32_t mp = grid.nb[dir_plus(ta)][m];
    if (mp >= 0) sum += ut[mp];
  }
  return 0.25 * sum;
}

// Velocity of an open a-face whose centre lies in the wall (no momentum unknown of its own)
// under the wall-function model: the mean of its momentum-carrying a-face neighbours, i.e.
// the first cells' velocity continued with zero gradient into the sliver of fluid next to
// the wall (the wall function's first-cell velocity is a slip velocity; the wall stress is
// applied on the momentum faces). Returns false when no neighbour carries momentum.
inline bool wall_extended_velocity(const FluidGrid& grid, const double* phi, int a, std::size_t c,
                                   double& value) {
  double sum = 0;
  int count = 0;
  for (int d = 0; d < 6; ++d) {
    const std::int32_t q = grid.nb[d][c];
    if (q >= 0 && grid.active[a][q]) {
      sum += phi[q];
      ++count;
    }
  }
  if (count == 0) return false;
  value = sum / count;
  return true;
}

// van Leer limited slope from the two one-sided differences.
inline double van_leer(double a, double b) {
  const double ab = a * b;
  return ab > 0 ? 2.0 * ab / (a + b) : 0.0;
}

// One 1D sweep of the flux-limited Lax-Wendroff update (van Leer limiter, TVD for
// |courant| <= 1) of the face value phi[c] advected with Courant number `courant` along
// the sweep direction. nbm/nbp: neighbours along the sweep; usable: which neighbours carry
// a fluid velocity (the others are extrapolated with zero gradient, so convection never
// imports the solid's zero velocity: wall friction is the diffusion system's job).
inline double convective_update(const double* phi, const std::int32_t* nbm, const std::int32_t* nbp,
                                const std::uint8_t* usable, std::size_t c, double courant) {
  const double pc = phi[c];
  const std::int32_t m1 = nbm[c], p1 = nbp[c];
  const bool okm1 = m1 >= 0 && usable[m1], okp1 = p1 >= 0 && usable[p1];
  const double fm1 = okm1 ? phi[m1] : pc;
  const double fp1 = okp1 ? phi[p1] : pc;
  double fplus, fminus;
  if (courant > 0) {
    const std::int32_t m2 = okm1 ? nbm[m1] : -1;
    const double fm2 = (m2 >= 0 && usable[m2]) ? phi[m2] : fm1;
    const double lw = 0.5 * (1.0 - courant);
    fplus = pc + lw * van_leer(fp1 - pc, pc - fm1);
    fminus = fm1 + lw * van_leer(pc - fm1, fm1 - fm2);
  } else {
    const std::int32_t p2 = okp1 ? nbp[p1] : -1;
    const double fp2 = (p2 >= 0 && usable[p2]) ? phi[p2] : fp1;
    const double lw = 0.5 * (1.0 + courant);
    fplus = fp1 - lw * van_leer(fp2 - fp1, fp1 - pc);
    fminus = pc - lw * van_leer(fp1 - pc, pc - fm1);
  }
  return pc - courant * (fplus - fminus);
}

} // namespace elbow::gas
