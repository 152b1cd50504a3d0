// SPDX-License-Identifier: MIT
// The momentum predictor of the projection method, as four systems (docs/gas.md,
// "Convection" and "Diffusion and sources"): face viscosity, advecting velocity,
// convection sweeps, and diffusion with the wall stress and the sources.
#include "systems/gas/gas_kernels.hpp"
#include "systems/gas/gas_parallel.hpp"
#include "systems/gas/gas_systems.hpp"
#include "systems/gas/wall_stress.hpp"
#include <algorithm>
#include <array>
#include <cmath>

namespace elbow {

void gas_face_viscosity(const FluidGrid& grid, const GasSolverSettings& s,
                        const GasTurbulence& turbulence, const GasVolumeFraction& vf,
                        GasFaceViscosity& face_viscosity) {
  const double nu_mol = s.viscosity / s.density;
  const bool trad = s.model == GasModel::traditional;
  const std::vector<double>& nu_t = turbulence.nu_t;
  gas::parallel_blocks(grid.n_cells, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c)
      for (int a = 0; a < 3; ++a) {
        const std::int32_t m = grid.nb[dir_minus(a)][c];
        const double nt = m >= 0 ? 0.5 * (nu_t[c] + nu_t[m]) : nu_t[c];
        const double ef =
            m >= 0 ? gas::face_eps(trad, vf.eps_g, std::int32_t(c), m) : (trad ? vf.eps_g[c] : 1.0);
        face_viscosity.nu_face.component(a)[c] = ef * (nu_mol + nt);
      }
  });
}

void gas_face_forcing(const FluidGrid& grid, const GasSolverSettings& s,
                      const GasPressure& pressure, const GasVolumeFraction& vf,
                      const GasMomentumSource& source, GasFaceForcing& forcing) {
  const bool trad = s.model == GasModel::traditional;
  const double rho = s.density, k = 1.0 / (s.density * grid.h);
  const double h3 = grid.h * grid.h * grid.h;
  const std::vector<double>& p = pressure.p;
  const FaceSourceMap& map = grid.source_map;
  forcing.received = gas::deterministic_reduce<Vec3>(
      grid.n_cells, Vec3::Zero(),
      [&](std::size_t b, std::size_t e) {
        Vec3 received = Vec3::Zero();
        for (int a = 0; a < 3; ++a) {
          double* fa = forcing.a.component(a);
          const double* Sa = source.S.component(a);
          const std::uint32_t* off = map.offset[a].data();
          const std::int32_t* cell = map.cell[a].data();
          const double* weight = map.weight[a].data();
          const double ga = s.gravity[a];
          for (std::size_t c = b; c < e; ++c) {
            const auto fk = FaceKind(grid.face[a][c]);
            if (fk != FaceKind::interior && fk != FaceKind::outlet) {
              fa[c] = 0.0;
              continue;
            }
            const std::int32_t m = grid.nb[dir_minus(a)][c];
            const double ef = gas::face_eps(trad, vf.eps_g, std::int32_t(c), m);
            double sf = 0.0; // the face's share of the cells' sources, N/m^3
            for (std::uint32_t j = off[c]; j < off[c + 1]; ++j)
              sf += weight[j] * Sa[cell[j]];
            received[a] += h3 * sf;
            fa[c] = -k * (p[c] - p[m]) + ga - sf / (ef * rho);
          }
        }
        return received;
      },
      [](const Vec3& x, const Vec3& y) { return Vec3(x + y); });
  forcing.interval_end = source.interval_end;
}

void gas_advecting_velocity(const FluidGrid& grid, const GasVelocity& velocity,
                            GasAdvectingVelocity& advecting) {
  const Vec3Array& u = velocity.u;
  gas::parallel_blocks(grid.n_cells, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c)
      for (int a = 0; a < 3; ++a)
        for (int t = 0; t < 2; ++t)
          advecting.tangential[t].component(a)[c] =
              gas::tangential_average(grid, u, a, (a + 1 + t) % 3, c);
  });
}

void gas_convection(const FluidGrid& grid, const GasSolverSettings& s, const GasVelocity& velocity,
                    const GasAdvectingVelocity& advecting, const GasFaceForcing& forcing,
                    GasPredictedVelocity& predicted, GasConvectionReport& report) {
  const std::size_t n = grid.n_cells;
  const double h = grid.h, dt = s.dt;
  const Vec3Array& u = velocity.u;
  const std::array<Vec3Array, 2>& adv = advecting.tangential;
  // advecting velocity along sweep direction d at an a-face
  auto advecting_component = [&](int d, int a) -> const double* {
    return d == a ? u.component(a) : adv[d == (a + 1) % 3 ? 0 : 1].component(a);
  };
  // CFL per direction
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
            const double un = std::abs(u.component(a)[c]), t0 = std::abs(adv[0].component(a)[c]),
                         t1 = std::abs(adv[1].component(a)[c]);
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
  report = GasConvectionReport{};
  int passes[3];
  for (int d = 0; d < 3; ++d) {
    const double c = cfl.d[d] * dt / h;
    report.max_cfl = std::max(report.max_cfl, c);
    passes[d] = std::max(1, int(std::ceil(c / s.max_substep_cfl - 1e-12)));
    report.convective_substeps = std::max(report.convective_substeps, passes[d]);
    report.convective_passes += passes[d];
  }
  report.max_cfl_sum = cfl.sum * dt / h;

  // sweeps alternate between the two buffers; the result ends in u_star
  const int total = report.convective_passes;
  Vec3Array* cur = total % 2 == 0 ? &predicted.u_star : &predicted.scratch;
  Vec3Array* nxt = total % 2 == 0 ? &predicted.scratch : &predicted.u_star;
  // first half of the explicit forcing (Strang splitting around convection: the steady
  // state does not depend on dt to first order)
  gas::parallel_blocks(n, [&](std::size_t b, std::size_t e) {
    for (int a = 0; a < 3; ++a) {
      const double* ua = u.component(a);
      const double* fa = forcing.a.component(a);
      const std::uint8_t* act = grid.active[a].data();
      double* out = cur->component(a);
      for (std::size_t c = b; c < e; ++c)
        out[c] = act[c] ? ua[c] + 0.5 * dt * fa[c] : ua[c];
    }
  });
  for (int d = 0; d < 3; ++d) {
    const double kd = dt / passes[d] / h;
    for (int sub = 0; sub < passes[d]; ++sub) {
      gas::parallel_blocks(n, [&](std::size_t b, std::size_t e) {
        const std::int32_t* nbm = grid.nb[dir_minus(d)].data();
        const std::int32_t* nbp = grid.nb[dir_plus(d)].data();
        for (int a = 0; a < 3; ++a) {
          const double* phi = cur->component(a);
          double* out = nxt->component(a);
          const double* vel = advecting_component(d, a);
          const std::uint8_t* act = grid.active[a].data();
          const std::uint8_t* ok = grid.usable[a].data();
          for (std::size_t c = b; c < e; ++c) {
            const double courant = vel[c] * kd;
            out[c] = (!act[c] || courant == 0)
                         ? phi[c]
                         : gas::convective_update(phi, nbm, nbp, ok, c, courant);
          }
        }
      });
      std::swap(cur, nxt);
    }
  }
}

void gas_diffusion_sources(const FluidGrid& grid, const GasSolverSettings& s,
                           const GasVelocity& velocity, const GasAdvectingVelocity& advecting,
                           const GasFaceViscosity& face_viscosity, const GasTurbulence& turbulence,
                           const GasVolumeFraction& vf, const GasFaceForcing& forcing,
                           const GasDragCoefficient& drag, GasPredictedVelocity& predicted,
                           GasDiffusionReport& report) {
  const std::size_t n = grid.n_cells;
  const double h = grid.h, dt = s.dt;
  const double nu_mol = s.viscosity / s.density;
  const bool trad = s.model == GasModel::traditional;
  const bool wall_fn = s.wall_functions();
  const Vec3Array& nu_face = face_viscosity.nu_face;
  report = GasDiffusionReport{};
  const double nu_max = gas::deterministic_max(n, [&](std::size_t b, std::size_t e) {
    double v = 0;
    for (std::size_t c = b; c < e; ++c)
      for (int a = 0; a < 3; ++a)
        v = std::max(v, nu_face.component(a)[c]);
    return v;
  });
  const int ndiff = std::max(1, int(std::ceil(dt * 6.5 * nu_max / (h * h))));
  report.diffusive_substeps = ndiff;
  const double dtd = dt / ndiff;
  const double ih2 = 1.0 / (h * h);
  Vec3Array* cur = &predicted.u_star;
  Vec3Array* nxt = &predicted.scratch;
  for (int sub = 0; sub < ndiff; ++sub) {
    const double first = sub == 0 ? 1.0 : 0.0; // sources once over the step
    const GasLimiterCounts lim = gas::deterministic_reduce<GasLimiterCounts>(
        n, GasLimiterCounts{},
        [&](std::size_t b, std::size_t e) {
          GasLimiterCounts lc;
          for (int a = 0; a < 3; ++a)
            for (std::size_t b0 = b; b0 < e; b0 += gas::wall_stress_batch) {
              const std::size_t e0 = std::min(e, b0 + gas::wall_stress_batch);
              const double* phi = cur->component(a);
              double* out = nxt->component(a);
              const double* nf = nu_face.component(a);
              const double* fa = forcing.a.component(a);
              // The wall-function stress coefficients of the chunk's wall faces first, the law
              // inverted for all of them together; the loop below takes them in cell order.
              std::array<double, gas::wall_stress_batch> coefficient;
              if (wall_fn)
                gas::face_wall_stress_coefficients(grid, velocity.u, advecting.tangential,
                                                   turbulence.u_tau, nu_mol, a, b0, e0,
                                                   coefficient.data(), lc.log_law_floor);
              std::size_t next_wall = 0;
              for (std::size_t c = b0; c < e0; ++c) {
                const auto fk = FaceKind(grid.face[a][c]);
                const std::int32_t m = grid.nb[dir_minus(a)][c];
                if (!grid.active[a][c]) {
                  // open faces whose centre is in the wall carry no momentum of their own.
                  // Wall-function model: they take their neighbours' momentum (zero-gradient
                  // continuation; resetting them to rest made them a momentum sink: +0.4 q in
                  // the bend). Laminar model: the fluid there is beyond the no-slip point of
                  // the Shortley-Weller walls, so they start from rest. Both then feel the
                  // forcing (a hydrostatic balance stays exact) and the projection.
                  if (fk == FaceKind::interior || fk == FaceKind::outlet) {
                    double extended = 0;
                    if (sub != 0)
                      out[c] = phi[c];
                    else if (wall_fn && gas::wall_extended_velocity(grid, phi, a, c, extended))
                      out[c] = extended + 0.5 * dt * fa[c];
                    else
                      out[c] = dt * fa[c];
                  } else {
                    out[c] = phi[c];
                  }
                  continue;
                }
                const double pc = phi[c];
                const double nuc = nf[c];
                const double ef = gas::face_eps(trad, vf.eps_g, std::int32_t(c), m);
                double expl = 0, impl = 0;
                const std::int32_t wl = grid.wall_link[a][c];
                if (wl < 0) {
                  for (int d = 0; d < 6; ++d) {
                    const std::int32_t q = grid.nb[d][c];
                    expl += 0.5 * (nuc + nf[q]) * (phi[q] - pc);
                  }
                  expl *= ih2;
                } else {
                  gas::WallStress ws; // face_wall_stress's, from the batch above
                  if (wall_fn) {
                    ws.other = gas::face_other_velocity(advecting.tangential, a, c);
                    ws.coefficient = coefficient[next_wall++];
                  }
                  const Vec3 nrm = grid.walls.normal.get(wl);
                  double wall_area = 0; // sum of |n_d| over the wall crossings (area / h^2)
                  for (int d = 0; d < 3; ++d) {
                    const float thm = grid.walls.theta[dir_minus(d)][wl];
                    const float thp = grid.walls.theta[dir_plus(d)][wl];
                    const std::int32_t qm = grid.nb[dir_minus(d)][c], qp = grid.nb[dir_plus(d)][c];
                    // each side: regular neighbour (theta 0), or the wall at theta h
                    const double hm = thm > 0 ? thm * h : h, hp = thp > 0 ? thp * h : h;
                    const double fac = wall_fn ? 1.0 / h : 2.0 / (hm + hp);
                    double flux = 0, wall_coeff = 0;
                    if (thp == 0)
                      flux += 0.5 * (nuc + nf[qp]) * (phi[qp] - pc) / hp;
                    else if (wall_fn)
                      wall_area += std::abs(nrm[d]);
                    else
                      wall_coeff += nuc / hp; // Shortley-Weller: u = 0 at the crossing
                    if (thm == 0)
                      flux += 0.5 * (nuc + nf[qm]) * (phi[qm] - pc) / hm;
                    else if (wall_fn)
                      wall_area += std::abs(nrm[d]);
                    else
                      wall_coeff += nuc / hm;
                    expl += fac * flux;
                    impl += fac * wall_coeff;
                  }
                  if (wall_fn && wall_area > 0) {
                    // stress along the tangential velocity only: (u_t)_a = u_a (1 - n_a^2) -
                    // n_a sum_{d != a} u_d n_d; the u_a part implicit
                    const double cA = ws.coefficient * wall_area * ef;
                    impl += cA * (1.0 - nrm[a] * nrm[a]);
                    expl += cA * nrm[a] * (ws.other.dot(nrm));
                  }
                }
                // second half of the forcing, with the diffusion's first sub-step
                const double inv_e = 1.0 / ef;
                out[c] = (pc + dtd * expl * inv_e + first * 0.5 * dt * fa[c]) /
                         (1.0 + dtd * impl * inv_e);
              }
            }
          return lc;
        },
        [](GasLimiterCounts x, const GasLimiterCounts& y) { return x += y; });
    report.limiters += lim;
    std::swap(cur, nxt);
  }
  if (cur != &predicted.u_star) std::swap(predicted.u_star, predicted.scratch);
  // Point-implicit drag (docs/coupling.md): with the particle reaction linearised in the gas
  // velocity about the velocity u_ref the particles saw, S(u) ~ S + B (u^{n+1} - u_ref),
  // u^{n+1} = u_ref + (u*_explicit - u_ref) / (1 + dt B_f / (eps_f rho)), so a rope cell
  // cannot overshoot the particles' speed. Without overlap u_ref = u^n.
  if (drag.B.size() == grid.n_cells) {
    const double k = dt / s.density;
    const FaceSourceMap& map = grid.source_map;
    gas::parallel_blocks(n, [&](std::size_t b, std::size_t e) {
      for (int a = 0; a < 3; ++a) {
        double* us = predicted.u_star.component(a);
        const double* un = velocity.u.component(a);
        // linearised about the velocity the particles saw (u^n without overlap)
        const double* ur = drag.reference_u.size() == n ? drag.reference_u.component(a) : un;
        const std::uint32_t* off = map.offset[a].data();
        const std::int32_t* cell = map.cell[a].data();
        const double* weight = map.weight[a].data();
        for (std::size_t c = b; c < e; ++c) {
          const auto fk = FaceKind(grid.face[a][c]);
          if (!grid.active[a][c] || (fk != FaceKind::interior && fk != FaceKind::outlet)) continue;
          const std::int32_t m = grid.nb[dir_minus(a)][c];
          double bf = 0.0; // the face's share of the cells' drag coefficients, as S
          for (std::uint32_t j = off[c]; j < off[c + 1]; ++j)
            bf += weight[j] * drag.B[std::size_t(cell[j])];
          if (bf <= 0.0) continue;
          const double ef = gas::face_eps(trad, vf.eps_g, std::int32_t(c), m);
          us[c] = ur[c] + (us[c] - ur[c]) / (1.0 + k * bf / ef);
        }
      }
    });
  }
}

} // namespace elbow
