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

// What the section sums share: the grid, the fields, the section of every stored cell
// (ghosts sit before (-1) or after (ns) all sections) and the face-area sums of the end
// pressures.
struct SectionSums {
  const FluidGrid& grid;
  const Vec3Array& u;
  const std::vector<double>& p;
  double rho;
  int ns;
  std::vector<int> sec;
  std::vector<double> p_in, a_in, p_out, a_out;
  std::vector<Vec3> tangent; // per fluid cell: the flow direction (leg axis, bend tangent)
  bool in_section(int k) const { return k >= 0 && k < ns; }
};

// Cell terms: weight and the pressure on the wall part of each cut cell (the wall's area
// vector is minus the sum of the open face area vectors).
void add_cell_terms(const SectionSums& t, const Vec3& gravity, GasLossBreakdown& out) {
  const FluidGrid& grid = t.grid;
  const double h2 = grid.h * grid.h, h3 = h2 * grid.h;
  for (std::size_t c = 0; c < grid.n_fluid; ++c) {
    GasSectionBalance& b = out.sections[t.sec[c]];
    b.weight += t.rho * grid.volume_fraction[c] * h3 * gravity;
    Vec3 open_out = Vec3::Zero();
    for (int a = 0; a < 3; ++a) {
      const double am = FaceKind(grid.face[a][c]) != FaceKind::closed ? grid.open[a][c] : 0.0;
      const std::int32_t pl = grid.nb[dir_plus(a)][c];
      const double ap =
          pl >= 0 && FaceKind(grid.face[a][pl]) != FaceKind::closed ? grid.open[a][pl] : 0.0;
      open_out[a] = ap - am;
    }
    b.wall_pressure += t.p[c] * h2 * open_out;
  }
}

// Face terms on the section boundaries: momentum flux and pressure.
void add_face_terms(SectionSums& t, GasLossBreakdown& out) {
  const FluidGrid& grid = t.grid;
  const double h2 = grid.h * grid.h;
  for (std::size_t c = 0; c < grid.n_cells; ++c)
    for (int a = 0; a < 3; ++a) {
      const std::int32_t m = grid.nb[dir_minus(a)][c];
      if (m < 0 || FaceKind(grid.face[a][c]) == FaceKind::closed) continue;
      const int sc = t.sec[c], sm = t.sec[m];
      if (sc == sm || (!t.in_section(sc) && !t.in_section(sm))) continue;
      const double A = grid.open[a][c] * h2;
      Vec3 U;
      U[a] = t.u.component(a)[c];
      for (int d = 1; d <= 2; ++d)
        U[(a + d) % 3] = gas::tangential_average(grid, t.u, a, (a + d) % 3, c);
      const double pf = 0.5 * (t.p[c] + t.p[m]); // ghosts: inlet copies, outlet p = 0
      Vec3 ea = Vec3::Zero();
      ea[a] = 1.0;
      // seen from c the face is a minus face (outward -e_a), from m a plus face (+e_a)
      const int upstream = std::min(sc, sm), downstream = std::max(sc, sm);
      for (const auto& [k, sign] : {std::pair{sc, -1.0}, std::pair{sm, 1.0}}) {
        if (!t.in_section(k)) continue;
        GasSectionBalance& b = out.sections[k];
        b.momentum_change += t.rho * sign * U[a] * A * U;
        b.end_pressure -= pf * A * sign * ea;
        // along the flow at the end the face lies on: the entry (axis_in) or the exit
        b.momentum_along_flow +=
            t.rho * sign * U[a] * A * U.dot(k == downstream ? b.axis_in : b.axis_out);
      }
      if (t.in_section(downstream)) {
        t.p_in[downstream] += pf * A;
        t.a_in[downstream] += A;
      }
      if (t.in_section(upstream)) {
        t.p_out[upstream] += pf * A;
        t.a_out[upstream] += A;
      }
    }
}

// Wall shear of the law of the wall on the cut faces (the predictor's wall term).
void add_wall_shear(const SectionSums& t, const GasTurbulence& turbulence, double nu,
                    GasLossBreakdown& out) {
  const FluidGrid& grid = t.grid;
  const double h3 = grid.h * grid.h * grid.h;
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
      for (int d = 1; d <= 2; ++d)
        other[(a + d) % 3] = gas::tangential_average(grid, t.u, a, (a + d) % 3, c);
      const gas::WallStress ws =
          gas::face_wall_stress(grid, t.u, other, turbulence.u_tau, nu, a, c, wl);
      const double ut_a = t.u.component(a)[c] * (1.0 - nrm[a] * nrm[a]) - nrm[a] * other.dot(nrm);
      const double force = -t.rho * h3 * ws.coefficient * wall_area * ut_a;
      out.sections[t.sec[c]].wall_shear[a] += force;
      out.sections[t.sec[c]].wall_shear_along_flow += force * t.tangent[c][a];
    }
}

// Each section's end pressures, residual, Blasius friction, hydrostatic and excess loss.
void close_sections(const SectionSums& t, const PipeSystem& pipe, const Vec3& gravity,
                    GasLossBreakdown& out) {
  for (int k = 0; k < t.ns; ++k) {
    GasSectionBalance& b = out.sections[k];
    const PipeSegment& seg = pipe.segments[k];
    b.p_in = t.a_in[k] > 0 ? t.p_in[k] / t.a_in[k] : 0.0;
    b.p_out = t.a_out[k] > 0 ? t.p_out[k] / t.a_out[k] : 0.0;
    b.residual = b.end_pressure + b.wall_pressure + b.wall_shear + b.weight - b.momentum_change;
    if (seg.kind == PipeSegmentSpec::Kind::straight)
      b.wall_shear_axial = b.wall_shear.dot(seg.axis_in);
    b.friction_blasius = out.blasius_gradient * (seg.s_end - seg.s_begin);
    b.hydrostatic = -t.rho * gravity.dot(seg.end - seg.start);
    b.excess_loss = (b.p_in - b.p_out) - b.friction_blasius - b.hydrostatic;
  }
}

} // namespace

GasLossBreakdown gas_loss_breakdown(const FluidGrid& grid, const GasSolverSettings& s,
                                    const PipeSystem& pipe, const GasVelocity& velocity,
                                    const GasPressure& pressure, const GasTurbulence& turbulence) {
  GasLossBreakdown out;
  const int ns = int(pipe.segments.size());
  if (ns == 0 || grid.n_fluid == 0) return out;
  const double rho = s.density, nu = s.viscosity / s.density, D = 2.0 * pipe.radius;
  out.pipe_radius = pipe.radius;
  out.bulk_velocity = s.inlet_velocity;
  out.dynamic_pressure = 0.5 * rho * out.bulk_velocity * out.bulk_velocity;
  out.reynolds = rho * out.bulk_velocity * D / s.viscosity;
  const double f_blasius = 0.316 * std::pow(out.reynolds, -0.25);
  out.blasius_gradient = f_blasius * out.dynamic_pressure / D;

  SectionSums t{grid,
                velocity.u,
                pressure.p,
                rho,
                ns,
                std::vector<int>(grid.n_cells),
                std::vector<double>(ns, 0.0),
                std::vector<double>(ns, 0.0),
                std::vector<double>(ns, 0.0),
                std::vector<double>(ns, 0.0),
                std::vector<Vec3>(grid.n_fluid)};
  for (std::size_t c = 0; c < grid.n_cells; ++c) {
    if (c >= grid.n_fluid) {
      t.sec[c] = FluidCellKind(grid.kind[c]) == FluidCellKind::inlet_ghost ? -1 : ns;
      continue;
    }
    const double s_c = pipe_wall_query(pipe, cell_centre(grid, c)).arc_length;
    t.sec[c] = int(segment_at(pipe, s_c));
    const PipeSegment& seg = pipe.segments[std::size_t(t.sec[c])];
    t.tangent[c] = seg.kind == PipeSegmentSpec::Kind::straight ? seg.axis_in
                                                               : centreline_at(pipe, s_c).tangent;
  }
  out.sections.resize(std::size_t(ns));
  for (int k = 0; k < ns; ++k) {
    GasSectionBalance& b = out.sections[k];
    const PipeSegment& seg = pipe.segments[k];
    b.name = piece_name(pipe, std::size_t(k));
    b.s_begin = seg.s_begin;
    b.s_end = seg.s_end;
    b.axis_in = seg.axis_in;
    b.axis_out = seg.axis_out;
  }
  add_cell_terms(t, s.gravity, out);
  add_face_terms(t, out);
  if (s.wall_functions()) add_wall_shear(t, turbulence, nu, out);
  close_sections(t, pipe, s.gravity, out);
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
  const double f = f_blasius;
  for (int k = 0; k < ns; ++k) {
    if (pipe.segments[k].kind != PipeSegmentSpec::Kind::bend) continue;
    BendLoss bend{out.sections[k].name, out.sections[k].excess_loss, 0, 0};
    if (k + 1 < ns && pipe.segments[k + 1].kind == PipeSegmentSpec::Kind::straight)
      bend.excess_loss += out.sections[k + 1].excess_loss;
    bend.loss_coefficient = bend.excess_loss / out.dynamic_pressure;
    bend.equivalent_length = bend.loss_coefficient * D / f;
    out.bends.push_back(bend);
  }
  return out;
}

} // namespace elbow
