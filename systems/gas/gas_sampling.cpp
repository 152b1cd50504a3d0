// SPDX-License-Identifier: MIT
#include "systems/gas/gas_sampling.hpp"
#include <cmath>

namespace elbow {

double gas_inlet_pressure(const FluidGrid& grid, const GasPressure& pressure) {
  double pa = 0, a = 0;
  for (std::size_t f = 0; f < grid.inlet_cell.size(); ++f) {
    std::int32_t c = grid.inlet_cell[f];
    const int ax = grid.inlet_axis_of[f];
    if (std::size_t(c) >= grid.n_fluid)
      c = grid.nb[dir_plus(ax)][c]; // owner is the ghost
    else if (FluidCellKind(grid.kind[c]) != FluidCellKind::fluid)
      continue;
    if (c < 0) continue;
    const double w = grid.open[ax][grid.inlet_cell[f]];
    pa += w * pressure.p[c];
    a += w;
  }
  return a > 0 ? pa / a : 0.0;
}

double gas_plane_flux(const FluidGrid& grid, const GasVelocity& velocity, int axis,
                      double coordinate) {
  const long k = std::lround((coordinate - grid.origin[axis]) / grid.h);
  const std::vector<std::int32_t>& idx = axis == 0 ? grid.ci : axis == 1 ? grid.cj : grid.ck;
  const double* ua = velocity.u.component(axis);
  double q = 0;
  for (std::size_t c = 0; c < grid.n_cells; ++c)
    if (idx[c] == k && FaceKind(grid.face[axis][c]) != FaceKind::closed)
      q += grid.open[axis][c] * ua[c];
  return q * grid.h * grid.h;
}

Vec3 gas_sample_velocity(const FluidGrid& g, const GasVelocity& velocity, const Vec3& x) {
  Vec3 out;
  for (int a = 0; a < 3; ++a) {
    double f[3];
    int i0[3];
    for (int d = 0; d < 3; ++d) {
      f[d] = (x[d] - g.origin[d]) / g.h - (d == a ? 0.0 : 0.5);
      i0[d] = int(std::floor(f[d]));
      f[d] -= i0[d];
    }
    double v = 0;
    for (int corner = 0; corner < 8; ++corner) {
      int ijk[3];
      double wgt = 1;
      for (int d = 0; d < 3; ++d) {
        const int o = (corner >> d) & 1;
        ijk[d] = i0[d] + o;
        if (d == g.periodic_axis) ijk[d] = ((ijk[d] % g.dims[d]) + g.dims[d]) % g.dims[d];
        wgt *= o ? f[d] : 1.0 - f[d];
      }
      if (ijk[0] < 0 || ijk[1] < 0 || ijk[2] < 0 || ijk[0] >= g.dims[0] || ijk[1] >= g.dims[1] ||
          ijk[2] >= g.dims[2])
        continue;
      const std::int32_t q =
          g.dense[ijk[0] + std::size_t(g.dims[0]) * (ijk[1] + std::size_t(g.dims[1]) * ijk[2])];
      if (q >= 0) v += wgt * velocity.u.component(a)[q];
    }
    out[a] = v;
  }
  return out;
}

double gas_sample_pressure(const FluidGrid& g, const GasPressure& pressure, const Vec3& x) {
  int ijk[3];
  for (int d = 0; d < 3; ++d) {
    ijk[d] = int(std::floor((x[d] - g.origin[d]) / g.h));
    if (ijk[d] < 0 || ijk[d] >= g.dims[d]) return std::nan("");
  }
  const std::int32_t q =
      g.dense[ijk[0] + std::size_t(g.dims[0]) * (ijk[1] + std::size_t(g.dims[1]) * ijk[2])];
  return q >= 0 ? pressure.p[q] : std::nan("");
}

} // namespace elbow
