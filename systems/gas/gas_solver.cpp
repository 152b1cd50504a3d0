// SPDX-License-Identifier: MIT
// Gas systems: boundary conditions, mixing-length turbulence, momentum predictor
// (sub-stepped MUSCL convection, cut-cell / wall-function diffusion, sources), velocity
// correction, diagnostics and the gas step. See docs/gas.md.
#include "systems/gas/gas_solver.hpp"
#include "systems/gas/gas_parallel.hpp"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace elbow {
namespace {

constexpr double kKappa = 0.41;
constexpr double kE = 9.8;
constexpr double kYplusLam = 11.225; // intersection of the linear and log laws
constexpr double kAplus = 26.0;      // van Driest

inline double* comp(Vec3Array& v, int a) {
  return a == 0 ? v.x.data() : a == 1 ? v.y.data() : v.z.data();
}
inline const double* comp(const Vec3Array& v, int a) {
  return a == 0 ? v.x.data() : a == 1 ? v.y.data() : v.z.data();
}

// Friction velocity from the law of the wall at distance y for speed u (linear law
// below y+ = 11.225, log law above); `guess` seeds the fixed-point iteration.
inline double friction_velocity(double u, double y, double nu, double guess) {
  if (!(u > 0) || !(y > 0)) return 0.0;
  const double ut_lam = std::sqrt(nu * u / y);
  if (y * ut_lam / nu < kYplusLam) return ut_lam;
  double ut = guess > 0 ? guess : 0.05 * u;
  for (int it = 0; it < 4; ++it) {
    const double arg = std::max(kE * y * ut / nu, 1.01);
    ut = kKappa * u / std::log(arg);
  }
  return ut;
}

// van Leer limited slope from the two one-sided differences.
inline double vl(double a, double b) {
  const double ab = a * b;
  return ab > 0 ? 2.0 * ab / (a + b) : 0.0;
}

double inlet_value(const FluidGrid& g, const GasSolverSettings& s, const Vec3& x) {
  if (s.inlet_profile == InletProfile::uniform) return s.inlet_velocity;
  Vec3 a = Vec3::Zero();
  a[g.inlet_axis] = g.inlet_sign;
  const Vec3 d = x - g.inlet_point;
  const double r = (d - d.dot(a) * a).norm();
  const double xi = std::clamp(1.0 - r / g.pipe_radius, 0.0, 1.0);
  return std::pow(xi, 1.0 / 7.0); // scaled to the bulk velocity by the caller
}

Vec3 face_centre(const FluidGrid& g, std::size_t q, int a) {
  Vec3 c(g.origin[0] + (g.ci[q] + 0.5) * g.h, g.origin[1] + (g.cj[q] + 0.5) * g.h,
         g.origin[2] + (g.ck[q] + 0.5) * g.h);
  c[a] -= 0.5 * g.h;
  return c;
}

} // namespace

std::string to_string(GasModel m) {
  return m == GasModel::simplified ? "simplified" : "traditional";
}
std::string to_string(TurbulenceModel m) {
  return m == TurbulenceModel::laminar ? "laminar" : "mixing_length";
}
std::string to_string(InletProfile m) {
  return m == InletProfile::uniform ? "uniform" : "developed";
}
std::optional<GasModel> gas_model_from_string(std::string_view s) {
  if (s == "simplified") return GasModel::simplified;
  if (s == "traditional") return GasModel::traditional;
  return std::nullopt;
}
std::optional<TurbulenceModel> turbulence_model_from_string(std::string_view s) {
  if (s == "mixing_length") return TurbulenceModel::mixing_length;
  if (s == "laminar") return TurbulenceModel::laminar;
  return std::nullopt;
}
std::optional<InletProfile> inlet_profile_from_string(std::string_view s) {
  if (s == "uniform") return InletProfile::uniform;
  if (s == "developed") return InletProfile::developed;
  return std::nullopt;
}

double gas_inlet_pressure(const FluidGrid& grid, const FluidCells& cells) {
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
    pa += w * cells.p[c];
    a += w;
  }
  return a > 0 ? pa / a : 0.0;
}

void init_fluid_cells(const FluidGrid& grid, const GasSolverSettings&, FluidCells& cells) {
  const std::size_t n = grid.n_cells;
  cells.u.assign(n, 0.0);
  cells.p.assign(n, 0.0);
  cells.nu_t.assign(n, 0.0);
  cells.u_tau.assign(n, 0.0);
  cells.eps_g.assign(n, 1.0);
  cells.eps_g_prev.assign(n, 1.0);
  cells.S.assign(n, 0.0);
  cells.uc.assign(n, 0.0);
}

void gas_boundary_conditions(const FluidGrid& grid, const GasSolverSettings& s, FluidCells& cells) {
  // inlet faces
  const std::size_t ni = grid.inlet_cell.size();
  double scale = s.inlet_velocity;
  if (s.inlet_profile == InletProfile::developed && ni) {
    double q = 0;
    for (std::size_t f = 0; f < ni; ++f) {
      const std::int32_t c = grid.inlet_cell[f];
      const int a = grid.inlet_axis_of[f];
      q += grid.open[a][c] * inlet_value(grid, s, face_centre(grid, c, a));
    }
    scale = q > 0 ? s.inlet_velocity * (grid.inlet_area / (grid.h * grid.h)) / q : 0.0;
  }
  for (std::size_t f = 0; f < ni; ++f) {
    const std::int32_t c = grid.inlet_cell[f];
    const int a = grid.inlet_axis_of[f];
    const double v = s.inlet_profile == InletProfile::uniform
                         ? s.inlet_velocity
                         : scale * inlet_value(grid, s, face_centre(grid, c, a));
    comp(cells.u, a)[c] = grid.inlet_sign * v;
  }
  // ghost cells
  for (std::size_t q = grid.n_fluid; q < grid.n_cells; ++q) {
    const std::int32_t src = grid.ghost_source[q - grid.n_fluid];
    if (src < 0) continue;
    const bool inlet = FluidCellKind(grid.kind[q]) == FluidCellKind::inlet_ghost;
    for (int a = 0; a < 3; ++a) {
      double* u = comp(cells.u, a);
      const auto fk = FaceKind(grid.face[a][q]);
      if (fk == FaceKind::inlet || fk == FaceKind::outlet) continue; // plane faces
      if (inlet)
        u[q] = (a == grid.inlet_axis) ? u[src] : 0.0;
      else
        u[q] = u[src];
    }
    cells.eps_g[q] = cells.eps_g[src];
    cells.eps_g_prev[q] = cells.eps_g_prev[src];
    cells.p[q] = inlet ? cells.p[src] : 0.0;
  }
}

void gas_turbulence(const FluidGrid& grid, const GasSolverSettings& s, const Vec3Array& u,
                    Vec3Array& uc, std::vector<double>& u_tau, std::vector<double>& nu_t) {
  const std::size_t n = grid.n_cells, nf = grid.n_fluid;
  const double h = grid.h, R = grid.pipe_radius, nu = s.viscosity / s.density;
  const double nu_t_max = 0.1 * s.reference_velocity() * R;
  gas::parallel_blocks(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c)
      for (int a = 0; a < 3; ++a) {
        const double* ua = comp(u, a);
        const std::int32_t p = grid.nb[dir_plus(a)][c];
        comp(uc, a)[c] = 0.5 * (ua[c] + (p >= 0 ? ua[p] : 0.0));
      }
  });
  if (s.turbulence == TurbulenceModel::laminar) {
    std::fill(nu_t.begin(), nu_t.end(), 0.0);
    return;
  }
  gas::parallel_blocks(nf, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) {
      const double y = grid.wall_distance[c];
      const double speed = std::sqrt(uc.x[c] * uc.x[c] + uc.y[c] * uc.y[c] + uc.z[c] * uc.z[c]);
      // friction velocity and van Driest damping only in the wall cells: one cell further
      // out y+ > 100 on the bend grids and the damping factor is 1 to 1e-3
      double ut = 0, damp = 1.0;
      if (grid.near_wall[c]) {
        ut = friction_velocity(speed, std::max(y, 0.05 * h), nu, u_tau[c]);
        damp = 1.0 - std::exp(-y * ut / (nu * kAplus));
      }
      u_tau[c] = ut;
      double nt;
      if (grid.near_wall[c]) {
        nt = kKappa * ut * std::max(y, 0.05 * h) * damp * damp;
      } else {
        // velocity gradient tensor G[i][j] = d u_i / d x_j at the cell centre
        double G[3][3];
        for (int i = 0; i < 3; ++i) {
          const double* ui = comp(u, i);
          const double* uci = comp(uc, i);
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
        const double Smag = std::sqrt(2.0 * ss);
        const double eta = std::clamp(1.0 - y / R, 0.0, 1.0);
        const double e2 = eta * eta;
        const double lm = R * (0.14 - 0.08 * e2 - 0.06 * e2 * e2) * damp;
        nt = lm * lm * Smag;
      }
      nu_t[c] = std::min(nt, nu_t_max);
    }
  });
  for (std::size_t c = nf; c < n; ++c) {
    const std::int32_t src = grid.ghost_source[c - nf];
    nu_t[c] = src >= 0 ? nu_t[src] : 0.0;
    u_tau[c] = src >= 0 ? u_tau[src] : 0.0;
  }
}

PredictorReport gas_momentum_predictor(const FluidGrid& grid, const GasSolverSettings& s,
                                       const FluidCells& cells, GasWorkspace& w) {
  const std::size_t n = grid.n_cells;
  const double h = grid.h, dt = s.dt, rho = s.density;
  const double nu_mol = s.viscosity / s.density;
  const bool trad = s.model == GasModel::traditional;
  const bool wall_fn = s.turbulence == TurbulenceModel::mixing_length;
  if (w.u_star.size() != n) {
    w.u_star.assign(n, 0.0);
    w.u_tmp.assign(n, 0.0);
    w.adv[0].assign(n, 0.0);
    w.adv[1].assign(n, 0.0);
    w.nu_face.assign(n, 0.0);
  }
  const Vec3Array& u = cells.u;
  // 1. face viscosity (eps * nu_eff) and the frozen tangential advecting velocities
  gas::parallel_blocks(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c)
      for (int a = 0; a < 3; ++a) {
        const std::int32_t m = grid.nb[dir_minus(a)][c];
        const double nt = m >= 0 ? 0.5 * (cells.nu_t[c] + cells.nu_t[m]) : cells.nu_t[c];
        const double ef =
            trad ? (m >= 0 ? 0.5 * (cells.eps_g[c] + cells.eps_g[m]) : cells.eps_g[c]) : 1.0;
        comp(w.nu_face, a)[c] = ef * (nu_mol + nt);
        for (int t = 0; t < 2; ++t) {
          const int ta = (a + 1 + t) % 3;
          const double* ut = comp(u, ta);
          // the four ta-faces around this a-face: of cells c, c+ta, m, m+ta
          double sum = ut[c];
          const std::int32_t cp = grid.nb[dir_plus(ta)][c];
          if (cp >= 0) sum += ut[cp];
          if (m >= 0) {
            sum += ut[m];
            const std::int32_t mp = grid.nb[dir_plus(ta)][m];
            if (mp >= 0) sum += ut[mp];
          }
          comp(w.adv[t], a)[c] = 0.25 * sum;
        }
      }
  });
  // 2. CFL per direction
  PredictorReport rep;
  struct Cfl {
    double d[3] = {0, 0, 0};
    double sum = 0;
  };
  const Cfl cfl = gas::deterministic_reduce<Cfl>(
      n, Cfl{},
      [&](std::size_t b, std::size_t e) {
        Cfl r;
        for (std::size_t c = b; c < e; ++c)
          for (int a = 0; a < 3; ++a) {
            if (!grid.active[a][c]) continue;
            const double un = std::abs(comp(u, a)[c]), t0 = std::abs(comp(w.adv[0], a)[c]),
                         t1 = std::abs(comp(w.adv[1], a)[c]);
            r.d[a] = std::max(r.d[a], un);
            r.d[(a + 1) % 3] = std::max(r.d[(a + 1) % 3], t0);
            r.d[(a + 2) % 3] = std::max(r.d[(a + 2) % 3], t1);
            r.sum = std::max(r.sum, un + t0 + t1);
          }
        return r;
      },
      [](Cfl x, const Cfl& y) {
        for (int d = 0; d < 3; ++d)
          x.d[d] = std::max(x.d[d], y.d[d]);
        x.sum = std::max(x.sum, y.sum);
        return x;
      });
  int npass[3];
  rep.max_cfl = 0;
  for (int d = 0; d < 3; ++d) {
    const double c = cfl.d[d] * dt / h;
    rep.max_cfl = std::max(rep.max_cfl, c);
    npass[d] = std::max(1, int(std::ceil(c / s.max_substep_cfl - 1e-12)));
    rep.convective_substeps = std::max(rep.convective_substeps, npass[d]);
    rep.convective_passes += npass[d];
  }
  rep.max_cfl_sum = cfl.sum * dt / h;

  // 3. convection: dimensionally split (x, y, z sweeps), each direction sub-stepped to
  //    its own CFL <= max_substep_cfl; in each 1D sweep a flux-limited Lax-Wendroff
  //    update (van Leer limiter, TVD for CFL <= 1), advecting velocity frozen at u^n.
  Vec3Array* cur = &w.u_tmp;
  Vec3Array* nxt = &w.u_star;
  *cur = u;
  for (int d = 0; d < 3; ++d) {
    const double dts = dt / npass[d];
    const double kd = dts / h;
    for (int sub = 0; sub < npass[d]; ++sub) {
      gas::parallel_blocks(n, [&](std::size_t b, std::size_t e) {
        const std::int32_t* nbm = grid.nb[dir_minus(d)].data();
        const std::int32_t* nbp = grid.nb[dir_plus(d)].data();
        for (int a = 0; a < 3; ++a) {
          const double* phi = comp(*cur, a);
          double* out = comp(*nxt, a);
          const double* vel_arr = d == a ? comp(u, a) : comp(w.adv[d == (a + 1) % 3 ? 0 : 1], a);
          const std::uint8_t* act = grid.active[a].data();
          const std::uint8_t* ok = grid.usable[a].data();
          for (std::size_t c = b; c < e; ++c) {
            const double pc = phi[c];
            const double nu_c = vel_arr[c] * kd;
            if (!act[c] || nu_c == 0) {
              out[c] = pc;
              continue;
            }
            // neighbours that are not fluid velocities (walls, cut faces centred in the
            // wall) are extrapolated (zero gradient): the wall shear is the diffusion
            // system's job, convection must not import the solid's zero velocity
            const std::int32_t m1 = nbm[c], p1 = nbp[c];
            const bool okm1 = m1 >= 0 && ok[m1], okp1 = p1 >= 0 && ok[p1];
            const double fm1 = okm1 ? phi[m1] : pc;
            const double fp1 = okp1 ? phi[p1] : pc;
            double fplus, fminus;
            if (nu_c > 0) {
              const std::int32_t m2 = okm1 ? nbm[m1] : -1;
              const double fm2 = (m2 >= 0 && ok[m2]) ? phi[m2] : fm1;
              const double lw = 0.5 * (1.0 - nu_c);
              fplus = pc + lw * vl(fp1 - pc, pc - fm1);
              fminus = fm1 + lw * vl(pc - fm1, fm1 - fm2);
            } else {
              const std::int32_t p2 = okp1 ? nbp[p1] : -1;
              const double fp2 = (p2 >= 0 && ok[p2]) ? phi[p2] : fp1;
              const double lw = 0.5 * (1.0 + nu_c);
              fplus = fp1 - lw * vl(fp2 - fp1, fp1 - pc);
              fminus = pc - lw * vl(fp1 - pc, pc - fm1);
            }
            out[c] = pc - nu_c * (fplus - fminus);
          }
        }
      });
      std::swap(cur, nxt);
    }
  }
  // result of convection is in *cur

  // 4. diffusion (explicit, sub-stepped if needed; wall terms point-implicit) + sources
  const double nu_max = gas::deterministic_max(n, [&](std::size_t b, std::size_t e) {
    double v = 0;
    for (std::size_t c = b; c < e; ++c)
      for (int a = 0; a < 3; ++a)
        v = std::max(v, comp(w.nu_face, a)[c]);
    return v;
  });
  const int ndiff = std::max(1, int(std::ceil(dt * 6.5 * nu_max / (h * h))));
  rep.diffusive_substeps = ndiff;
  const double dtd = dt / ndiff;
  const double ih2 = 1.0 / (h * h);
  for (int sub = 0; sub < ndiff; ++sub) {
    gas::parallel_blocks(n, [&](std::size_t b, std::size_t e) {
      for (int a = 0; a < 3; ++a) {
        const double* phi = comp(*cur, a);
        double* out = comp(*nxt, a);
        const double* nf = comp(w.nu_face, a);
        const double* Sa = comp(cells.S, a);
        const double ga = s.gravity[a];
        for (std::size_t c = b; c < e; ++c) {
          const auto fk = FaceKind(grid.face[a][c]);
          if (!grid.active[a][c]) {
            // open faces whose centre is in the wall carry no momentum of their own: they
            // start from rest and feel only the body forces (so that a hydrostatic balance
            // stays exact); the projection gives them their velocity
            if (fk == FaceKind::interior || fk == FaceKind::outlet) {
              const std::int32_t m = grid.nb[dir_minus(a)][c];
              const double ef = trad ? 0.5 * (cells.eps_g[c] + cells.eps_g[m]) : 1.0;
              const double Sf = 0.5 * (Sa[c] + Sa[m]);
              out[c] = sub == 0 ? dt * (ga - Sf / (ef * rho)) : phi[c];
            } else {
              out[c] = phi[c];
            }
            continue;
          }
          const double pc = phi[c];
          const double nuc = nf[c];
          const std::int32_t m = grid.nb[dir_minus(a)][c];
          const double ef = trad ? 0.5 * (cells.eps_g[c] + cells.eps_g[m]) : 1.0;
          double expl = 0, impl = 0;
          const std::int32_t wl = grid.wall_link[a][c];
          if (wl < 0) {
            for (int d = 0; d < 6; ++d) {
              const std::int32_t q = grid.nb[d][c];
              expl += 0.5 * (nuc + nf[q]) * (phi[q] - pc);
            }
            expl *= ih2;
          } else {
            // wall data of this unknown
            bool wf = false;
            double cw_per_n = 0;    // u_tau^2 / (|u_t| h): wall-function coefficient per |n_d|
            double wall_area = 0;   // sum of |n_d| over the wall crossings (projected area / h^2)
            Vec3 Uo = Vec3::Zero(); // the other two velocity components at this face
            if (wall_fn) {
              const double ut0 = comp(w.adv[0], a)[c], ut1 = comp(w.adv[1], a)[c];
              Uo[(a + 1) % 3] = ut0;
              Uo[(a + 2) % 3] = ut1;
              Vec3 U = Uo;
              U[a] = comp(u, a)[c];
              const Vec3 nrm = grid.walls.normal.get(wl);
              const Vec3 Ut = U - U.dot(nrm) * nrm;
              const double sp = Ut.norm();
              const double y = grid.walls.normal_distance[wl];
              // finite-volume wall stress from the law of the wall at this face, also in
              // the viscous sublayer (linear law: tau = mu u / y). Shortley-Weller here would
              // pin faces very close to the wall, whose interior links then carry the
              // turbulent viscosity across a whole cell: friction grows as the grid is refined
              const double utau = friction_velocity(sp, y, nu_mol, cells.u_tau[c]);
              wf = true;
              cw_per_n = sp > 0 ? utau * utau / (sp * h) : nu_mol / (y * h);
            }
            const Vec3 nrm = grid.walls.normal.get(wl);
            for (int d = 0; d < 3; ++d) {
              const float thm = grid.walls.theta[dir_minus(d)][wl];
              const float thp = grid.walls.theta[dir_plus(d)][wl];
              const std::int32_t qm = grid.nb[dir_minus(d)][c], qp = grid.nb[dir_plus(d)][c];
              // flux on each side (per h), regular / wall / zero-gradient
              double hm = h, hp = h;
              if (thm > 0) hm = thm * h;
              if (thp > 0) hp = thp * h;
              double fac;
              if (wf)
                fac = 1.0 / h;
              else
                fac = 2.0 / (hm + hp);
              double e_ = 0, i_ = 0;
              if (thp == 0)
                e_ += 0.5 * (nuc + nf[qp]) * (phi[qp] - pc) / hp;
              else if (thp > 0) {
                if (wf)
                  wall_area += std::abs(nrm[d]);
                else
                  i_ += nuc / hp;
              }
              if (thm == 0)
                e_ += 0.5 * (nuc + nf[qm]) * (phi[qm] - pc) / hm;
              else if (thm > 0) {
                if (wf)
                  wall_area += std::abs(nrm[d]);
                else
                  i_ += nuc / hm;
              }
              expl += fac * e_;
              impl += fac * i_;
            }
            if (wf && wall_area > 0) {
              // wall stress along the tangential velocity only: F_a = -c A (u_t)_a with
              // (u_t)_a = u_a (1 - n_a^2) - n_a sum_{d != a} u_d n_d; the u_a part implicit
              const double cA = cw_per_n * wall_area * ef;
              impl += cA * (1.0 - nrm[a] * nrm[a]);
              expl += cA * nrm[a] * (Uo.dot(nrm));
            }
          }
          const double Sf = m >= 0 ? 0.5 * (Sa[c] + Sa[m]) : Sa[c];
          const double src = ga - Sf / (ef * rho);
          const double inv_e = 1.0 / ef;
          const double first = sub == 0 ? 1.0 : 0.0; // sources once over the step
          out[c] = (pc + dtd * expl * inv_e + first * dt * src) / (1.0 + dtd * impl * inv_e);
        }
      }
    });
    std::swap(cur, nxt);
  }
  if (cur != &w.u_star) std::swap(w.u_star, *cur);
  return rep;
}

void gas_velocity_correction(const FluidGrid& grid, const GasSolverSettings& s,
                             const std::vector<double>& p, const Vec3Array& u_star, Vec3Array& u) {
  const double k = s.dt / (s.density * grid.h);
  gas::parallel_blocks(grid.n_cells, [&](std::size_t b, std::size_t e) {
    for (int a = 0; a < 3; ++a) {
      const double* us = comp(u_star, a);
      double* uo = comp(u, a);
      for (std::size_t c = b; c < e; ++c) {
        const auto fk = FaceKind(grid.face[a][c]);
        if (fk == FaceKind::interior || fk == FaceKind::outlet) {
          const std::int32_t m = grid.nb[dir_minus(a)][c];
          uo[c] = us[c] - k * (p[c] - p[m]);
        } else if (fk == FaceKind::closed) {
          uo[c] = 0.0;
        } else {
          uo[c] = us[c];
        }
      }
    }
  });
}

FluxReport gas_fluxes(const FluidGrid& grid, const GasSolverSettings& s, const FluidCells& cells) {
  FluxReport rep;
  const double h2 = grid.h * grid.h;
  const bool trad = s.model == GasModel::traditional;
  auto face_eps = [&](std::int32_t c, std::int32_t m) {
    return trad ? 0.5 * (cells.eps_g[c] + cells.eps_g[m]) : 1.0;
  };
  for (std::size_t f = 0; f < grid.inlet_cell.size(); ++f) {
    const std::int32_t c = grid.inlet_cell[f];
    const int a = grid.inlet_axis_of[f];
    rep.inlet += grid.inlet_sign * grid.open[a][c] * face_eps(c, grid.nb[dir_minus(a)][c]) *
                 comp(cells.u, a)[c] * h2;
  }
  for (std::size_t f = 0; f < grid.outlet_cell.size(); ++f) {
    const std::int32_t c = grid.outlet_cell[f];
    const int a = grid.outlet_axis_of[f];
    rep.outlet += grid.outlet_sign * grid.open[a][c] * face_eps(c, grid.nb[dir_minus(a)][c]) *
                  comp(cells.u, a)[c] * h2;
  }
  const double vol = grid.h * h2;
  const double norm = 1.0 / (s.reference_velocity() * h2);
  rep.max_divergence = gas::deterministic_max(grid.n_fluid, [&](std::size_t b, std::size_t e) {
    double v = 0;
    for (std::size_t i = b; i < e; ++i) {
      double div = 0;
      for (int a = 0; a < 3; ++a) {
        const double* ua = comp(cells.u, a);
        if (FaceKind(grid.face[a][i]) != FaceKind::closed)
          div -= grid.open[a][i] * face_eps(std::int32_t(i), grid.nb[dir_minus(a)][i]) * ua[i];
        const std::int32_t p = grid.nb[dir_plus(a)][i];
        if (p >= 0 && FaceKind(grid.face[a][p]) != FaceKind::closed)
          div += grid.open[a][p] * face_eps(std::int32_t(i), p) * ua[p];
      }
      div *= h2;
      if (trad)
        div += grid.volume_fraction[i] * vol * (cells.eps_g[i] - cells.eps_g_prev[i]) / s.dt;
      v = std::max(v, std::abs(div) * norm);
    }
    return v;
  });
  return rep;
}

double gas_plane_flux(const FluidGrid& grid, const FluidCells& cells, int axis, double coordinate) {
  const long k = std::lround((coordinate - grid.origin[axis]) / grid.h);
  const std::vector<std::int32_t>& idx = axis == 0 ? grid.ci : axis == 1 ? grid.cj : grid.ck;
  const double* ua = comp(cells.u, axis);
  double q = 0;
  for (std::size_t c = 0; c < grid.n_cells; ++c)
    if (idx[c] == k && FaceKind(grid.face[axis][c]) != FaceKind::closed)
      q += grid.open[axis][c] * ua[c];
  return q * grid.h * grid.h;
}

Vec3 gas_sample_velocity(const FluidGrid& g, const FluidCells& cells, const Vec3& x) {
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
      if (q >= 0) v += wgt * comp(cells.u, a)[q];
    }
    out[a] = v;
  }
  return out;
}

double gas_sample_pressure(const FluidGrid& g, const FluidCells& cells, const Vec3& x) {
  int ijk[3];
  for (int d = 0; d < 3; ++d) {
    ijk[d] = int(std::floor((x[d] - g.origin[d]) / g.h));
    if (ijk[d] < 0 || ijk[d] >= g.dims[d]) return std::nan("");
  }
  const std::int32_t q =
      g.dense[ijk[0] + std::size_t(g.dims[0]) * (ijk[1] + std::size_t(g.dims[1]) * ijk[2])];
  return q >= 0 ? cells.p[q] : std::nan("");
}

GasStepReport gas_step(const FluidGrid& grid, const GasSolverSettings& s, FluidCells& cells,
                       GasWorkspace& work, PressureSolverState& pressure) {
  using clk = std::chrono::steady_clock;
  auto since = [](clk::time_point t0) {
    return std::chrono::duration<double>(clk::now() - t0).count();
  };
  GasStepReport rep;
  auto t0 = clk::now();
  gas_boundary_conditions(grid, s, cells);
  rep.t_boundary = since(t0);
  t0 = clk::now();
  gas_turbulence(grid, s, cells.u, cells.uc, cells.u_tau, cells.nu_t);
  rep.t_turbulence = since(t0);
  t0 = clk::now();
  const PredictorReport pr = gas_momentum_predictor(grid, s, cells, work);
  rep.t_predictor = since(t0);
  t0 = clk::now();
  const PressureReport ps =
      gas_pressure_solve(grid, s, cells.eps_g, cells.eps_g_prev, work.u_star, pressure, cells.p);
  rep.t_pressure = since(t0);
  t0 = clk::now();
  gas_velocity_correction(grid, s, cells.p, work.u_star, cells.u);
  rep.t_correction = since(t0);
  t0 = clk::now();
  gas_boundary_conditions(grid, s, cells);
  const FluxReport fr = gas_fluxes(grid, s, cells);
  // this step's eps_g becomes the reference for the next step's d(eps)/dt
  if (s.model == GasModel::traditional) cells.eps_g_prev = cells.eps_g;
  rep.t_boundary += since(t0);
  rep.poisson_iterations = ps.iterations;
  rep.poisson_residual = ps.residual;
  rep.max_cfl = pr.max_cfl;
  rep.max_cfl_sum = pr.max_cfl_sum;
  rep.convective_substeps = pr.convective_substeps;
  rep.convective_passes = pr.convective_passes;
  rep.diffusive_substeps = pr.diffusive_substeps;
  rep.inlet_flux = fr.inlet;
  rep.outlet_flux = fr.outlet;
  rep.max_divergence = fr.max_divergence;
  return rep;
}

GasPhase make_gas_phase(const PipeSystem& pipe, const GasSolverSettings& s) {
  GasPhase g;
  FluidGridOptions o;
  o.cell_size = s.cell_size;
  g.grid = build_fluid_grid(pipe, o);
  init_fluid_cells(g.grid, s, g.cells);
  init_pressure_solver(g.grid, g.pressure);
  return g;
}

} // namespace elbow
