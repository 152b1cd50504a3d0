// SPDX-License-Identifier: MIT
// Pressure projection: the weighted (face-fraction x eps_g) Poisson equation, solved by
// conjugate gradients preconditioned with one symmetric geometric multigrid V-cycle
// (aggregation 2x2x2, damped Jacobi smoothing, dense Cholesky on the coarsest level),
// warm-started from the previous pressure. All loops are fixed-range parallel loops and
// all reductions are fixed-block, fixed-order sums: results do not depend on threads.
#include "systems/gas/gas_kernels.hpp"
#include "systems/gas/gas_parallel.hpp"
#include "systems/gas/gas_systems.hpp"
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace elbow {
namespace {

constexpr double kOmega = 0.75; // damped Jacobi weight
constexpr int kSweeps = 2;      // pre- and post-smoothing sweeps
constexpr std::size_t kCoarsest = 160;

void matvec(const PoissonLevel& L, const std::vector<double>& x, std::vector<double>& y) {
  gas::parallel_blocks(L.n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      double s = L.diag[i] * x[i];
      for (int d = 0; d < 6; ++d)
        s -= L.w[d][i] * x[L.nb[d][i]];
      y[i] = s;
    }
  });
}

// Builds the coarse levels' structure from level 0's (parents, children, neighbours).
void build_hierarchy(PressureSolverState& st) {
  while (st.levels.back().n > kCoarsest && st.levels.size() < 12) {
    PoissonLevel& F = st.levels.back();
    // coarse coordinates: we need the fine cells' integer coordinates; stored in b/r? no:
    // they are kept in F.parent temporarily as packed keys by the caller (see below).
    std::unordered_map<std::int64_t, std::int32_t> index;
    std::vector<std::int64_t> keys(F.n);
    std::array<int, 3> cd{(F.dims[0] + 1) / 2, (F.dims[1] + 1) / 2, (F.dims[2] + 1) / 2};
    std::vector<std::int32_t> parent(F.n);
    std::vector<std::int64_t> ckeys;
    for (std::size_t i = 0; i < F.n; ++i) {
      const std::int64_t key = F.parent[i]; // packed fine coordinate (see init)
      const std::int64_t fx = key % F.dims[0], fy = (key / F.dims[0]) % F.dims[1],
                         fz = key / (std::int64_t(F.dims[0]) * F.dims[1]);
      const std::int64_t ck = fx / 2 + cd[0] * (fy / 2 + std::int64_t(cd[1]) * (fz / 2));
      auto it = index.find(ck);
      if (it == index.end()) {
        it = index.emplace(ck, std::int32_t(ckeys.size())).first;
        ckeys.push_back(ck);
      }
      parent[i] = it->second;
    }
    if (ckeys.size() >= F.n) break; // no coarsening possible
    PoissonLevel C;
    C.n = ckeys.size();
    C.dims = cd;
    C.child_start.assign(C.n + 1, 0);
    for (std::size_t i = 0; i < F.n; ++i)
      ++C.child_start[parent[i] + 1];
    for (std::size_t c = 0; c < C.n; ++c)
      C.child_start[c + 1] += C.child_start[c];
    C.child.resize(F.n);
    {
      std::vector<std::int32_t> fill(C.child_start.begin(), C.child_start.end() - 1);
      for (std::size_t i = 0; i < F.n; ++i)
        C.child[fill[parent[i]]++] = std::int32_t(i);
    }
    for (int d = 0; d < 6; ++d) {
      C.nb[d].resize(C.n);
      for (std::size_t c = 0; c < C.n; ++c)
        C.nb[d][c] = std::int32_t(c);
      C.w[d].assign(C.n, 0.0);
    }
    for (std::size_t i = 0; i < F.n; ++i)
      for (int d = 0; d < 6; ++d) {
        const std::int32_t j = F.nb[d][i];
        if (j == std::int32_t(i)) continue;
        const std::int32_t P = parent[i], Q = parent[j];
        if (P != Q) C.nb[d][P] = Q;
      }
    C.diag.assign(C.n, 0.0);
    C.inv_diag.assign(C.n, 0.0);
    C.x.assign(C.n, 0.0);
    C.b.assign(C.n, 0.0);
    C.r.assign(C.n, 0.0);
    C.parent.resize(C.n);
    for (std::size_t c = 0; c < C.n; ++c)
      C.parent[c] = std::int32_t(ckeys[c]);
    F.parent = parent;
    st.levels.push_back(std::move(C));
  }
  // the last level keeps packed keys in parent; it has no coarser level
  st.levels.back().parent.clear();
}

// Level-0 weights from the open fractions (x face eps_g for the traditional model), then
// the coarse weights by aggregation: a coarse face weight is the sum of the fine face
// weights through it divided by 2 (area doubles twice, distance doubles once).
void assemble(const FluidGrid& grid, bool use_eps, const std::vector<double>& eps,
              PressureSolverState& st) {
  PoissonLevel& L0 = st.levels[0];
  const std::size_t nf = grid.n_fluid;
  gas::parallel_blocks(nf, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      double diag = 0;
      for (int a = 0; a < 3; ++a) {
        // minus face of i
        {
          const auto fk = FaceKind(grid.face[a][i]);
          double w = 0;
          if (fk == FaceKind::interior || fk == FaceKind::outlet) {
            const std::int32_t m = grid.nb[dir_minus(a)][i];
            w = grid.open[a][i] * (use_eps ? 0.5 * (eps[i] + eps[m]) : 1.0);
          }
          diag += w;
          L0.w[dir_minus(a)][i] = fk == FaceKind::interior ? w : 0.0;
        }
        // plus face of i = minus face of its plus neighbour
        {
          const std::int32_t p = grid.nb[dir_plus(a)][i];
          double w = 0;
          FaceKind fk = FaceKind::closed;
          if (p >= 0) {
            fk = FaceKind(grid.face[a][p]);
            if (fk == FaceKind::interior || fk == FaceKind::outlet)
              w = grid.open[a][p] * (use_eps ? 0.5 * (eps[i] + eps[p]) : 1.0);
          }
          diag += w;
          L0.w[dir_plus(a)][i] = fk == FaceKind::interior ? w : 0.0;
        }
      }
      L0.diag[i] = diag;
      L0.inv_diag[i] = diag > 0 ? 1.0 / diag : 0.0;
    }
  });
  st.singular = true;
  for (std::size_t i = 0; i < nf && st.singular; ++i) {
    double off = 0;
    for (int d = 0; d < 6; ++d)
      off += L0.w[d][i];
    if (L0.diag[i] - off > 1e-12) st.singular = false;
  }
  for (std::size_t l = 1; l < st.levels.size(); ++l) {
    const PoissonLevel& F = st.levels[l - 1];
    PoissonLevel& C = st.levels[l];
    gas::parallel_blocks(C.n, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c) {
        double w[6] = {0, 0, 0, 0, 0, 0};
        double dir = 0;
        for (std::int32_t k = C.child_start[c]; k < C.child_start[c + 1]; ++k) {
          const std::int32_t i = C.child[k];
          double off = 0;
          for (int d = 0; d < 6; ++d) {
            off += F.w[d][i];
            const std::int32_t j = F.nb[d][i];
            if (j != i && F.parent[j] != std::int32_t(c)) w[d] += F.w[d][i];
          }
          dir += F.diag[i] - off;
        }
        double diag = 0.5 * dir;
        for (int d = 0; d < 6; ++d) {
          C.w[d][c] = 0.5 * w[d];
          diag += 0.5 * w[d];
        }
        C.diag[c] = diag;
        C.inv_diag[c] = diag > 0 ? 1.0 / diag : 0.0;
      }
    });
  }
  // dense Cholesky of the coarsest level (regularised when the system is singular)
  const PoissonLevel& K = st.levels.back();
  const std::size_t n = K.n;
  std::vector<double>& A = st.coarse_factor;
  A.assign(n * n, 0.0);
  double dmax = 0;
  for (std::size_t i = 0; i < n; ++i)
    dmax = std::max(dmax, K.diag[i]);
  for (std::size_t i = 0; i < n; ++i) {
    A[i * n + i] = K.diag[i] + (st.singular ? 1e-6 * dmax : 0.0) + (K.diag[i] > 0 ? 0 : 1);
    for (int d = 0; d < 6; ++d) {
      const std::size_t j = std::size_t(K.nb[d][i]);
      if (j != i) A[i * n + j] -= K.w[d][i];
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    double s = A[j * n + j];
    for (std::size_t k = 0; k < j; ++k)
      s -= A[j * n + k] * A[j * n + k];
    const double ljj = std::sqrt(std::max(s, 1e-300));
    A[j * n + j] = ljj;
    for (std::size_t i = j + 1; i < n; ++i) {
      double t = A[i * n + j];
      for (std::size_t k = 0; k < j; ++k)
        t -= A[i * n + k] * A[j * n + k];
      A[i * n + j] = t / ljj;
    }
  }
}

void coarse_solve(const PressureSolverState& st, const std::vector<double>& b,
                  std::vector<double>& x) {
  const std::size_t n = st.levels.back().n;
  const std::vector<double>& A = st.coarse_factor;
  for (std::size_t i = 0; i < n; ++i) {
    double s = b[i];
    for (std::size_t k = 0; k < i; ++k)
      s -= A[i * n + k] * x[k];
    x[i] = s / A[i * n + i];
  }
  for (std::size_t ii = n; ii-- > 0;) {
    double s = x[ii];
    for (std::size_t k = ii + 1; k < n; ++k)
      s -= A[k * n + ii] * x[k];
    x[ii] = s / A[ii * n + ii];
  }
}

// One damped-Jacobi sweep: x <- x + w D^-1 (b - A x) (tmp is scratch, swapped in).
void jacobi(PoissonLevel& L, bool zero_start) {
  if (zero_start) {
    gas::parallel_blocks(L.n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
        L.x[i] = kOmega * L.inv_diag[i] * L.b[i];
    });
    return;
  }
  gas::parallel_blocks(L.n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      double s = L.b[i] - L.diag[i] * L.x[i];
      for (int d = 0; d < 6; ++d)
        s += L.w[d][i] * L.x[L.nb[d][i]];
      L.r[i] = L.x[i] + kOmega * L.inv_diag[i] * s;
    }
  });
  L.x.swap(L.r);
}

void vcycle(PressureSolverState& st, std::size_t l) {
  PoissonLevel& L = st.levels[l];
  if (l + 1 == st.levels.size()) {
    coarse_solve(st, L.b, L.x);
    return;
  }
  for (int s = 0; s < kSweeps; ++s)
    jacobi(L, s == 0);
  // residual into r
  gas::parallel_blocks(L.n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      double s = L.b[i] - L.diag[i] * L.x[i];
      for (int d = 0; d < 6; ++d)
        s += L.w[d][i] * L.x[L.nb[d][i]];
      L.r[i] = s;
    }
  });
  PoissonLevel& C = st.levels[l + 1];
  gas::parallel_blocks(C.n, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) {
      double s = 0;
      for (std::int32_t k = C.child_start[c]; k < C.child_start[c + 1]; ++k)
        s += L.r[C.child[k]];
      C.b[c] = s;
    }
  });
  vcycle(st, l + 1);
  gas::parallel_blocks(L.n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      L.x[i] += C.x[L.parent[i]];
  });
  for (int s = 0; s < kSweeps; ++s)
    jacobi(L, false);
}

// z = M^-1 r by one V-cycle. r is lent to level 0 as its right-hand side (the cycle only reads
// it there) and z takes level 0's solution by a swap: no copies. Level 0's x may hold anything
// before a cycle: its first sweep starts from zero.
void precondition(PressureSolverState& st, std::vector<double>& r, std::vector<double>& z) {
  PoissonLevel& L = st.levels[0];
  L.b.swap(r);
  vcycle(st, 0);
  L.b.swap(r);
  z.swap(L.x);
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return gas::deterministic_sum(a.size(), [&](std::size_t s, std::size_t e) {
    double v = 0;
    for (std::size_t i = s; i < e; ++i)
      v += a[i] * b[i];
    return v;
  });
}
double max_abs(const std::vector<double>& a) {
  return gas::deterministic_max(a.size(), [&](std::size_t s, std::size_t e) {
    double v = 0;
    for (std::size_t i = s; i < e; ++i)
      v = std::max(v, std::abs(a[i]));
    return v;
  });
}

} // namespace

void init_pressure_solver(const FluidGrid& grid, PressureSolverState& st) {
  st = PressureSolverState{};
  PoissonLevel L0;
  const std::size_t n = grid.n_fluid;
  L0.n = n;
  L0.dims = grid.dims;
  for (int d = 0; d < 6; ++d) {
    L0.nb[d].resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t j = grid.nb[d][i];
      L0.nb[d][i] = (j >= 0 && std::size_t(j) < n) ? j : std::int32_t(i);
    }
    L0.w[d].assign(n, 0.0);
  }
  L0.diag.assign(n, 0.0);
  L0.inv_diag.assign(n, 0.0);
  L0.x.assign(n, 0.0);
  L0.b.assign(n, 0.0);
  L0.r.assign(n, 0.0);
  L0.parent.resize(n); // packed dense coordinates, consumed by build_hierarchy
  for (std::size_t i = 0; i < n; ++i)
    L0.parent[i] =
        std::int32_t(grid.ci[i] + grid.dims[0] * (grid.cj[i] + grid.dims[1] * grid.ck[i]));
  st.levels.push_back(std::move(L0));
  if (n == 0) throw std::invalid_argument("gas pressure: grid has no fluid cells");
  build_hierarchy(st);
  std::vector<double> ones;
  assemble(grid, false, ones, st);
  for (auto* v : {&st.x, &st.r, &st.z, &st.d, &st.q, &st.rhs})
    v->assign(n, 0.0);
}

void gas_pressure_solve(const FluidGrid& grid, const GasSolverSettings& settings,
                        const GasVolumeFraction& volume_fraction,
                        const GasPredictedVelocity& predicted, PressureSolverState& st,
                        GasPressure& pressure, GasPressureReport& rep) {
  const std::vector<double>& eps_g = volume_fraction.eps_g;
  const std::vector<double>& eps_g_prev = volume_fraction.eps_g_prev;
  const Vec3Array& u_star = predicted.u_star;
  std::vector<double>& p = pressure.p;
  const bool trad = settings.model == GasModel::traditional;
  if (trad) assemble(grid, true, eps_g, st);
  const std::size_t n = grid.n_fluid;
  const double h = grid.h, h2 = h * h, dt = settings.dt, rho = settings.density;
  const double scale = dt * h / rho; // x = scale * p
  const double rtol = settings.tolerance * settings.reference_velocity() * h2;
  const double cell_volume = h * h * h;
  std::vector<double>& b = st.rhs;
  std::vector<double>& x = st.x;
  // rhs = -(eps-weighted net outflow of u*) - V d(eps)/dt ; x from the previous pressure
  gas::parallel_blocks(n, [&](std::size_t s, std::size_t e) {
    for (std::size_t i = s; i < e; ++i) {
      double div = gas::cell_net_outflow(grid, u_star, trad, eps_g, i);
      div *= h2;
      if (trad) div += grid.volume_fraction[i] * cell_volume * (eps_g[i] - eps_g_prev[i]) / dt;
      b[i] = -div;
      x[i] = 0.0; // the increment starts from zero
    }
  });
  if (st.singular) {
    const double mean = gas::deterministic_sum(n,
                                               [&](std::size_t s, std::size_t e) {
                                                 double v = 0;
                                                 for (std::size_t i = s; i < e; ++i)
                                                   v += b[i];
                                                 return v;
                                               }) /
                        double(n);
    for (std::size_t i = 0; i < n; ++i)
      b[i] -= mean;
  }
  PoissonLevel& L0 = st.levels[0];
  std::vector<double>&r = st.r, &z = st.z, &d = st.d, &q = st.q;
  matvec(L0, x, q);
  gas::parallel_blocks(n, [&](std::size_t s, std::size_t e) {
    for (std::size_t i = s; i < e; ++i)
      r[i] = b[i] - q[i];
  });
  rep = GasPressureReport{};
  double rmax = max_abs(r);
  if (rmax > rtol || settings.min_iterations > 0) {
    precondition(st, r, z);
    d = z;
    double rz = dot(r, z);
    for (int it = 1; it <= settings.max_iterations; ++it) {
      matvec(L0, d, q);
      const double dq = dot(d, q);
      if (!(dq > 0)) break;
      const double alpha = rz / dq;
      rmax = gas::deterministic_max(n, [&](std::size_t s, std::size_t e) {
        double v = 0;
        for (std::size_t i = s; i < e; ++i) {
          x[i] += alpha * d[i];
          r[i] -= alpha * q[i];
          v = std::max(v, std::abs(r[i]));
        }
        return v;
      });
      rep.iterations = it;
      if (rmax <= rtol && it >= settings.min_iterations) break;
      precondition(st, r, z);
      const double rz_new = dot(r, z);
      const double beta = rz_new / rz;
      rz = rz_new;
      gas::parallel_blocks(n, [&](std::size_t s, std::size_t e) {
        for (std::size_t i = s; i < e; ++i)
          d[i] = z[i] + beta * d[i];
      });
    }
  }
  rep.residual = rmax / (settings.reference_velocity() * h2);
  gas::parallel_blocks(n, [&](std::size_t s, std::size_t e) {
    for (std::size_t i = s; i < e; ++i) {
      pressure.increment[i] = x[i] / scale;
      p[i] += pressure.increment[i];
    }
  });
  // inlet ghosts carry the pressure of the cell they face; outlet ghosts keep p = 0
  for (std::size_t q = n; q < grid.n_cells; ++q) {
    const std::int32_t src = grid.ghost_source[q - n];
    if (src >= 0 && FluidCellKind(grid.kind[q]) == FluidCellKind::inlet_ghost) {
      p[q] = p[src];
      pressure.increment[q] = pressure.increment[src];
    }
  }
}

} // namespace elbow
