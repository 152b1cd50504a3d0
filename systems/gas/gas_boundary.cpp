// SPDX-License-Identifier: MIT
// Gas fields' initial state and boundary conditions (docs/gas.md, "One gas step").
#include "systems/gas/gas_parallel.hpp"
#include "systems/gas/gas_systems.hpp"
#include <algorithm>
#include <cmath>

namespace elbow {
namespace {

// 1/7 power law of the developed inlet, unscaled (scaled to the bulk velocity below).
double developed_profile(const FluidGrid& g, const Vec3& x) {
  Vec3 a = Vec3::Zero();
  a[g.inlet_axis] = g.inlet_sign;
  const Vec3 d = x - g.inlet_point;
  const double r = (d - d.dot(a) * a).norm();
  const double xi = std::clamp(1.0 - r / g.pipe_radius, 0.0, 1.0);
  return std::pow(xi, 1.0 / 7.0);
}

Vec3 face_centre(const FluidGrid& g, std::size_t q, int a) {
  Vec3 c = cell_centre(g, q);
  c[a] -= 0.5 * g.h;
  return c;
}

} // namespace

void init_gas_fields(const FluidGrid& grid, GasVelocity& velocity, GasCellVelocity& centre,
                     GasPressure& pressure, GasTurbulence& turbulence,
                     GasVolumeFraction& volume_fraction, GasMomentumSource& source,
                     GasFaceViscosity& face_viscosity, GasFaceForcing& forcing,
                     GasAdvectingVelocity& advecting, GasPredictedVelocity& predicted) {
  const std::size_t n = grid.n_cells;
  velocity.u.assign(n, 0.0);
  centre.uc.assign(n, 0.0);
  pressure.p.assign(n, 0.0);
  pressure.increment.assign(n, 0.0);
  turbulence.nu_t.assign(n, 0.0);
  turbulence.u_tau.assign(n, 0.0);
  volume_fraction.eps_g.assign(n, 1.0);
  volume_fraction.eps_g_prev.assign(n, 1.0);
  source.S.assign(n, 0.0);
  face_viscosity.nu_face.assign(n, 0.0);
  forcing.a.assign(n, 0.0);
  for (Vec3Array& t : advecting.tangential)
    t.assign(n, 0.0);
  predicted.u_star.assign(n, 0.0);
  predicted.scratch.assign(n, 0.0);
}

void gas_volume_fraction_ghosts(const FluidGrid& grid, GasVolumeFraction& vf) {
  for (std::size_t q = grid.n_fluid; q < grid.n_cells; ++q) {
    const std::int32_t src = grid.ghost_source[q - grid.n_fluid];
    if (src < 0) continue;
    vf.eps_g[q] = vf.eps_g[src];
    vf.eps_g_prev[q] = vf.eps_g_prev[src];
  }
}

void gas_boundary_conditions(const FluidGrid& grid, const GasSolverSettings& s,
                             GasVelocity& velocity) {
  Vec3Array& u = velocity.u;
  const std::size_t ni = grid.inlet_cell.size();
  // developed profile: scaled so that the discrete inlet flow is U_b times the open area
  double scale = s.inlet_velocity;
  if (s.inlet_profile == InletProfile::developed && ni) {
    double q = 0;
    for (std::size_t f = 0; f < ni; ++f) {
      const std::int32_t c = grid.inlet_cell[f];
      const int a = grid.inlet_axis_of[f];
      q += grid.open[a][c] * developed_profile(grid, face_centre(grid, c, a));
    }
    scale = q > 0 ? s.inlet_velocity * (grid.inlet_area / (grid.h * grid.h)) / q : 0.0;
  }
  for (std::size_t f = 0; f < ni; ++f) {
    const std::int32_t c = grid.inlet_cell[f];
    const int a = grid.inlet_axis_of[f];
    const double v = s.inlet_profile == InletProfile::uniform
                         ? s.inlet_velocity
                         : scale * developed_profile(grid, face_centre(grid, c, a));
    u.component(a)[c] = grid.inlet_sign * v;
  }
  // ghost cells: inlet ghosts carry the inflow, outlet ghosts copy their upstream cell
  for (std::size_t q = grid.n_fluid; q < grid.n_cells; ++q) {
    const std::int32_t src = grid.ghost_source[q - grid.n_fluid];
    if (src < 0) continue;
    const bool inlet = FluidCellKind(grid.kind[q]) == FluidCellKind::inlet_ghost;
    for (int a = 0; a < 3; ++a) {
      double* ua = u.component(a);
      const auto fk = FaceKind(grid.face[a][q]);
      if (fk == FaceKind::inlet || fk == FaceKind::outlet) continue; // plane faces
      if (inlet)
        ua[q] = (a == grid.inlet_axis) ? ua[src] : 0.0;
      else
        ua[q] = ua[src];
    }
  }
}

void gas_cell_velocity(const FluidGrid& grid, const GasVelocity& velocity,
                       GasCellVelocity& centre) {
  gas::parallel_blocks(grid.n_cells, [&](std::size_t b, std::size_t e) {
    for (int a = 0; a < 3; ++a) {
      const double* ua = velocity.u.component(a);
      double* uca = centre.uc.component(a);
      const std::int32_t* plus = grid.nb[dir_plus(a)].data();
      for (std::size_t c = b; c < e; ++c)
        uca[c] = 0.5 * (ua[c] + (plus[c] >= 0 ? ua[plus[c]] : 0.0));
    }
  });
}

} // namespace elbow
