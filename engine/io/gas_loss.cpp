// SPDX-License-Identifier: MIT
// Momentum balance per pipe section and the bend loss coefficient (gas_loss.hpp).
#include "engine/io/gas_loss.hpp"
#include "systems/gas/gas_kernels.hpp"
#include "systems/gas/gas_sampling.hpp"
#include "systems/gas/wall_stress.hpp"
#include <cmath>
#include <fmt/format.h>

namespace elbow {
namespace {

Vec3 cell_centre(const FluidGrid& g, std::size_t c) {
  return {g.origin[0] + (g.ci[c] + 0.5) * g.h, g.origin[1] + (g.cj[c] + 0.5) * g.h,
          g.origin[2] + (g.ck[c] + 0.5) * g.h};
}

int section_of(const PipeSystem& pipe, double s) {
  const int n = int(pipe.segments.size());
  for (int k = 0; k < n; ++k)
    if (s < pipe.segments[k].s_end) return k;
  return n - 1;
}

std::string section_name(const PipeSystem& pipe, int k) {
  const int n = int(pipe.segments.size());
  if (pipe.segments[k].kind == PipeSegmentSpec::Kind::bend) {
    int b = 0;
    for (int j = 0; j <= k; ++j)
      b += pipe.segments[j].kind == PipeSegmentSpec::Kind::bend;
    return fmt::format("bend {}", b);
  }
  if (k == 0) return "inlet leg";
  if (k == n - 1) return "outlet leg";
  return fmt::format("leg {}", k + 1);
}

} // namespace

GasLossBreakdown gas_loss_breakdown(const FluidGrid& grid, const GasSolverSettings& s,
                                    const PipeSystem& pipe, const GasVelocity& velocity,
                                    const GasPressure& pressure, const GasTurbulence& turbulence) {
  GasLossBreakdown out;
  const int ns = int(pipe.segments.size());
  if (ns == 0 || grid.n_fluid == 0) return out;
  const double h = grid.h, h2 = h * h, h3 = h2 * h, rho = s.density;
  const double nu = s.viscosity / s.density, D = 2.0 * pipe.radius;
  const Vec3Array& u = velocity.u;
  const std::vector<double>& p = pressure.p;
  const bool wall_fn = s.turbulence == TurbulenceModel::mixing_length;

  out.bulk_velocity = s.inlet_velocity;
  out.dynamic_pressure = 0.5 * rho * out.bulk_velocity * out.bulk_velocity;
  out.reynolds = rho * out.bulk_velocity * D / s.viscosity;
  const double f_blasius = 0.316 * std::pow(out.reynolds, -0.25);
  out.blasius_gradient = f_blasius * out.dynamic_pressure / D;

  // section of every stored cell; ghosts sit before (-1) or after (ns) all sections
  std::vector<int> sec(grid.n_cells);
  for (std::size_t c = 0; c < grid.n_cells; ++c) {
    if (c >= grid.n_fluid)
      sec[c] = FluidCellKind(grid.kind[c]) == FluidCellKind::inlet_ghost ? -1 : ns;
    else
      sec[c] = section_of(pipe, pipe_wall_query(pipe, cell_centre(grid, c)).arc_length);
  }
  out.sections.resize(std::size_t(ns));
  std::vector<double> p_in(ns, 0.0), a_in(ns, 0.0), p_out(ns, 0.0), a_out(ns, 0.0);
  for (int k = 0; k < ns; ++k) {
    GasSectionBalance& b = out.sections[k];
    const PipeSegment& seg = pipe.segments[k];
    b.name = section_name(pipe, k);
    b.s_begin = seg.s_begin;
    b.s_end = seg.s_end;
    b.axis_in = seg.axis_in;
    b.axis_out = seg.axis_out;
  }
  auto in_section = [&](int k) { return k >= 0 && k < ns; };

  // cell terms: weight and the pressure on the wall part of each cut cell (the wall's
  // area vector is minus the sum of the open face area vectors)
  for (std::size_t c = 0; c < grid.n_fluid; ++c) {
    GasSectionBalance& b = out.sections[sec[c]];
    b.weight += rho * grid.volume_fraction[c] * h3 * s.gravity;
    Vec3 open_out = Vec3::Zero();
    for (int a = 0; a < 3; ++a) {
      const double am = FaceKind(grid.face[a][c]) != FaceKind::closed ? grid.open[a][c] : 0.0;
      const std::int32_t pl = grid.nb[dir_plus(a)][c];
      const double ap =
          pl >= 0 && FaceKind(grid.face[a][pl]) != FaceKind::closed ? grid.open[a][pl] : 0.0;
      open_out[a] = ap - am;
    }
    b.wall_pressure += p[c] * h2 * open_out;
  }
  // face terms on the section boundaries: momentum flux and pressure
  for (std::size_t c = 0; c < grid.n_cells; ++c)
    for (int a = 0; a < 3; ++a) {
      const std::int32_t m = grid.nb[dir_minus(a)][c];
      if (m < 0 || FaceKind(grid.face[a][c]) == FaceKind::closed) continue;
      const int sc = sec[c], sm = sec[m];
      if (sc == sm || (!in_section(sc) && !in_section(sm))) continue;
      const double A = grid.open[a][c] * h2;
      Vec3 U;
      U[a] = u.component(a)[c];
      for (int t = 1; t <= 2; ++t)
        U[(a + t) % 3] = gas::tangential_average(grid, u, a, (a + t) % 3, c);
      const double pf = 0.5 * (p[c] + p[m]); // ghosts: inlet copies, outlet p = 0
      Vec3 ea = Vec3::Zero();
      ea[a] = 1.0;
      // seen from c the face is a minus face (outward -e_a), from m a plus face (+e_a)
      const int upstream = std::min(sc, sm), downstream = std::max(sc, sm);
      for (const auto& [k, sign] : {std::pair{sc, -1.0}, std::pair{sm, 1.0}}) {
        if (!in_section(k)) continue;
        GasSectionBalance& b = out.sections[k];
        b.momentum_change += rho * sign * U[a] * A * U;
        b.end_pressure -= pf * A * sign * ea;
      }
      if (in_section(downstream)) {
        p_in[downstream] += pf * A;
        a_in[downstream] += A;
      }
      if (in_section(upstream)) {
        p_out[upstream] += pf * A;
        a_out[upstream] += A;
      }
    }
  // wall shear of the law of the wall on the cut faces (the predictor's wall term)
  if (wall_fn)
    for (std::size_t c = 0; c < grid.n_fluid; ++c)
      for (int a = 0; a < 3; ++a) {
        const std::int32_t wl = grid.wall_link[a][c];
        if (wl < 0 || !grid.active[a][c]) continue;
        const Vec3 nrm = grid.walls.normal.get(wl);
        double wall_area = 0;
        for (int d = 0; d < 6; ++d)
          if (grid.walls.theta[d][wl] > 0) wall_area += std::abs(nrm[d / 2]);
        if (wall_area == 0) continue;
        Vec3 other = Vec3::Zero();
        for (int t = 1; t <= 2; ++t)
          other[(a + t) % 3] = gas::tangential_average(grid, u, a, (a + t) % 3, c);
        const gas::WallStress ws =
            gas::face_wall_stress(grid, u, other, turbulence.u_tau, nu, a, c, wl);
        const double ut_a = u.component(a)[c] * (1.0 - nrm[a] * nrm[a]) - nrm[a] * other.dot(nrm);
        out.sections[sec[c]].wall_shear[a] -= rho * h3 * ws.coefficient * wall_area * ut_a;
      }
  for (int k = 0; k < ns; ++k) {
    GasSectionBalance& b = out.sections[k];
    const PipeSegment& seg = pipe.segments[k];
    b.p_in = a_in[k] > 0 ? p_in[k] / a_in[k] : 0.0;
    b.p_out = a_out[k] > 0 ? p_out[k] / a_out[k] : 0.0;
    b.residual = b.end_pressure + b.wall_pressure + b.wall_shear + b.weight - b.momentum_change;
    if (seg.kind == PipeSegmentSpec::Kind::straight)
      b.wall_shear_axial = b.wall_shear.dot(seg.axis_in);
    b.friction_blasius = out.blasius_gradient * (seg.s_end - seg.s_begin);
    b.hydrostatic = -rho * s.gravity.dot(seg.end - seg.start);
    b.excess_loss = (b.p_in - b.p_out) - b.friction_blasius - b.hydrostatic;
  }
  out.total_drop = out.sections.front().p_in - out.sections.back().p_out;
  // stations one diameter inside each end, as the run's pressure-drop monitor
  const Vec3 up = centreline_at(pipe, D).point,
             down = centreline_at(pipe, pipe.total_length - D).point;
  out.station_drop =
      gas_sample_pressure(grid, pressure, up) - gas_sample_pressure(grid, pressure, down);
  out.station_length = pipe.total_length - 2.0 * D;
  out.station_hydrostatic = -rho * s.gravity.dot(down - up);
  out.station_friction = out.blasius_gradient * out.station_length;
  out.bend_loss_coefficient =
      (out.station_drop - out.station_friction - out.station_hydrostatic) / out.dynamic_pressure;
  return out;
}

} // namespace elbow
