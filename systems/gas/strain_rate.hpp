// SPDX-License-Identifier: MIT
// The mean strain rate |S| = (2 S_ij S_ij)^1/2 at a cell centre of the MAC grid: one pure
// kernel for the mixing length (nu_t = l_m^2 |S|) and the k-epsilon production (nu_t |S|^2),
// docs/gas.md, "Turbulence".
#pragma once
#include "components/fluid_grid.hpp"
#include "components/vec3.hpp"
#include <cmath>
#include <cstdint>

namespace elbow::gas {

// 2 S_ij S_ij at cell c: exact face differences on the diagonal, central differences of the
// cell-centre velocity uc off it (one-sided at the edge of the stored cells).
inline double strain_rate_squared(const FluidGrid& grid, const Vec3Array& u, const Vec3Array& uc,
                                  std::size_t c) {
  const double h = grid.h;
  double G[3][3];
  for (int i = 0; i < 3; ++i) {
    const double* ui = u.component(i);
    const double* uci = uc.component(i);
    for (int j = 0; j < 3; ++j) {
      if (i == j) {
        const std::int32_t p = grid.nb[dir_plus(i)][c];
        G[i][i] = ((p >= 0 ? ui[p] : 0.0) - ui[c]) / h;
        continue;
      }
      const std::int32_t m = grid.nb[dir_minus(j)][c], p = grid.nb[dir_plus(j)][c];
      if (m >= 0 && p >= 0)
        G[i][j] = (uci[p] - uci[m]) / (2 * h);
      else if (p >= 0)
        G[i][j] = (uci[p] - uci[c]) / h;
      else if (m >= 0)
        G[i][j] = (uci[c] - uci[m]) / h;
      else
        G[i][j] = 0;
    }
  }
  double ss = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double sij = 0.5 * (G[i][j] + G[j][i]);
      ss += sij * sij;
    }
  return 2.0 * ss;
}

} // namespace elbow::gas
