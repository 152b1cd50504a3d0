// SPDX-License-Identifier: MIT
#include "systems/coupling/deposition.hpp"
#include "systems/coupling/kernel.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <numbers>
#include <tbb/task_arena.h>

namespace elbow {
namespace {

constexpr std::size_t width = CellStencils::width;

// Lattice index along one axis, wrapped on a periodic axis; -1 when off the grid.
inline int lattice_index(const FluidGrid& g, int axis, int i) {
  if (axis == g.periodic_axis) return (i % g.dims[axis] + g.dims[axis]) % g.dims[axis];
  return i >= 0 && i < g.dims[axis] ? i : -1;
}

// One particle's stencil; returns its group key.
std::uint32_t particle_stencil(const FluidGrid& g, const CellStencils& st, const Vec3& x,
                               std::int32_t* cell, double* weight, bool& resolved) {
  if (!x.allFinite()) { // left to the stability guard: no deposit
    resolved = false;
    std::fill(cell, cell + width, -1);
    std::fill(weight, weight + width, 0.0);
    return 0;
  }
  SplineWeights s[3];
  for (int a = 0; a < 3; ++a)
    s[a] = quadratic_bspline((x[a] - g.origin[a]) / g.h - 0.5);
  const double cell_volume = g.h * g.h * g.h;
  // Dense offsets of the three planes along each axis (-1: off the grid).
  std::int64_t off[3][3];
  const std::int64_t stride[3] = {1, g.dims[0], std::int64_t(g.dims[0]) * g.dims[1]};
  for (int b = 0; b < 3; ++b)
    for (int i = 0; i < 3; ++i) {
      const int l = lattice_index(g, b, s[b].first + i);
      off[b][i] = l < 0 ? -1 : l * stride[b];
    }
  std::size_t k = 0;
  double sum = 0;
  for (int c = 0; c < 3; ++c)
    for (int b = 0; b < 3; ++b) {
      if (off[2][c] < 0 || off[1][b] < 0) continue;
      const std::int64_t base = off[2][c] + off[1][b];
      const double wyz = s[1].w[b] * s[2].w[c];
      for (int a = 0; a < 3; ++a) {
        if (off[0][a] < 0) continue;
        const std::int32_t q = g.dense[std::size_t(base + off[0][a])];
        if (q < 0 || std::size_t(q) >= g.n_fluid || !(g.volume_fraction[q] > 0.0)) continue;
        const double w = s[0].w[a] * wyz;
        cell[k] = q;
        weight[k] = w;
        sum += w * g.volume_fraction[q];
        ++k;
      }
    }
  resolved = sum > 0.0;
  // W_pc / V_c = (w_c phi_c / sum) / (phi_c h^3) = w_c / (sum h^3).
  const double scale = resolved ? 1.0 / (sum * cell_volume) : 0.0;
  for (std::size_t e = 0; e < k; ++e)
    weight[e] *= scale;
  if (!resolved) k = 0;
  for (std::size_t e = k; e < width; ++e)
    cell[e] = -1, weight[e] = 0.0;
  // Group: the slab(s) of the planes the kernel spans across the slab axis.
  const int L = st.slab_axis, first = s[L].first, last = first + 2;
  if (L == g.periodic_axis && (first < 0 || last >= g.dims[L])) return std::uint32_t(2 * st.slabs);
  // Clamped to the grid: a particle off the grid has an empty stencil, any group will do.
  const int top = g.dims[L] - 1;
  const int lo = std::clamp(first, 0, top), hi = std::clamp(last, 0, top);
  const std::size_t slab = std::size_t(lo / CellStencils::slab_planes);
  const bool crosses = std::size_t(hi / CellStencils::slab_planes) != slab;
  return std::uint32_t(crosses ? st.slabs + slab : slab);
}

// Runs the deposition body on groups [first, last) stepping by `stride`, concurrently when
// the stencils say so; records the threads it ran on.
template <class Body>
void run_groups(const CellStencils& st, std::size_t first, std::size_t last, std::size_t stride,
                Body&& body, std::atomic<std::uint64_t>& threads, DepositionReport& report) {
  if (first >= last) return;
  const std::size_t count = (last - first + stride - 1) / stride;
  auto one = [&](std::size_t k) {
    const std::size_t g = first + k * stride;
    if (st.group_start[g] == st.group_start[g + 1]) return;
    const int t = tbb::this_task_arena::current_thread_index();
    threads.fetch_or(std::uint64_t(1) << (std::size_t(t < 0 ? 0 : t) % 64),
                     std::memory_order_relaxed);
    body(g);
  };
  if (!st.parallel || count < 2) {
    for (std::size_t k = 0; k < count; ++k)
      one(k);
    return;
  }
  report.concurrent_groups = std::max(report.concurrent_groups, count);
  tbb::parallel_for(std::size_t(0), count, one);
}

// Adds scale * W_pc / V_c * value_k[p] to out_k[c] for K per-particle quantities, in the
// fixed group order of CellStencils.
template <std::size_t K>
DepositionReport deposit(const CellStencils& st, const std::array<const double*, K>& value,
                         double scale, const std::array<double*, K>& out) {
  DepositionReport report;
  std::atomic<std::uint64_t> threads{0};
  auto body = [&](std::size_t g) {
    for (std::uint32_t m = st.group_start[g]; m < st.group_start[g + 1]; ++m) {
      const std::size_t p = st.members[m];
      const std::int32_t* cell = st.cell.data() + p * width;
      const double* weight = st.weight.data() + p * width;
      double v[K];
      for (std::size_t k = 0; k < K; ++k)
        v[k] = value[k][p];
      for (std::size_t e = 0; e < width && cell[e] >= 0; ++e) {
        const double w = weight[e] * scale;
        for (std::size_t k = 0; k < K; ++k)
          out[k][cell[e]] += w * v[k];
      }
    }
  };
  const std::size_t n = st.slabs;
  if (st.group_start.size() != 2 * n + 2) return report;      // never built
  run_groups(st, 0, n, 1, body, threads, report);             // inside one slab
  run_groups(st, n, 2 * n, 2, body, threads, report);         // across even slab boundaries
  run_groups(st, n + 1, 2 * n, 2, body, threads, report);     // across odd ones
  run_groups(st, 2 * n, 2 * n + 1, 1, body, threads, report); // around the periodic axis
  report.threads = std::size_t(std::popcount(threads.load()));
  return report;
}

} // namespace

void build_cell_stencils(const FluidGrid& grid, const Vec3Array& position, CellStencils& st) {
  const std::size_t n = position.size();
  st.slab_axis = int(std::max_element(grid.dims.begin(), grid.dims.end()) - grid.dims.begin());
  st.slabs = std::size_t(std::max(1, (grid.dims[st.slab_axis] + CellStencils::slab_planes - 1) /
                                         CellStencils::slab_planes));
  st.cell.resize(n * width);
  st.weight.resize(n * width);
  st.parallel = n >= st.serial_below;
  std::vector<std::uint32_t> key(n);
  std::atomic<std::uint64_t> unresolved{0};
  auto stencil_range = [&](std::size_t begin, std::size_t end) {
    std::uint64_t lost = 0;
    for (std::size_t p = begin; p < end; ++p) {
      bool resolved = false;
      key[p] = particle_stencil(grid, st, position.get(p), st.cell.data() + p * width,
                                st.weight.data() + p * width, resolved);
      lost += !resolved;
    }
    unresolved.fetch_add(lost, std::memory_order_relaxed);
  };
  if (st.parallel)
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, default_particle_grain),
        [&](const tbb::blocked_range<std::size_t>& r) { stencil_range(r.begin(), r.end()); });
  else
    stencil_range(0, n);
  st.unresolved = unresolved.load();
  // Counting sort of the slots by group (stable: slot order inside a group).
  const std::size_t groups = 2 * st.slabs + 1;
  st.group_start.assign(groups + 1, 0);
  for (std::size_t p = 0; p < n; ++p)
    ++st.group_start[key[p] + 1];
  for (std::size_t g = 0; g < groups; ++g)
    st.group_start[g + 1] += st.group_start[g];
  st.members.resize(n);
  std::vector<std::uint32_t> fill(st.group_start.begin(), st.group_start.end() - 1);
  for (std::size_t p = 0; p < n; ++p)
    st.members[fill[key[p]]++] = std::uint32_t(p);
}

GasFractionReport gas_volume_fraction(const FluidGrid& grid, const CellStencils& stencils,
                                      const std::vector<double>& radius, double floor,
                                      std::vector<double>& eps_g) {
  GasFractionReport report;
  eps_g.resize(grid.n_cells, 1.0);
  std::fill(eps_g.begin(), eps_g.begin() + std::ptrdiff_t(grid.n_fluid), 0.0);
  std::vector<double> volume(radius.size());
  for (std::size_t p = 0; p < radius.size(); ++p)
    volume[p] = 4.0 / 3.0 * std::numbers::pi * radius[p] * radius[p] * radius[p];
  report.deposition = deposit<1>(stencils, {volume.data()}, 1.0, {eps_g.data()});
  for (std::size_t c = 0; c < grid.n_fluid; ++c) {
    const double gas = 1.0 - eps_g[c];
    report.min_unclamped = std::min(report.min_unclamped, gas);
    report.clamped += gas < floor;
    eps_g[c] = std::max(gas, floor);
  }
  return report;
}

bool cell_stencil(const FluidGrid& grid, const Vec3& x, std::int32_t* cell, double* weight) {
  CellStencils layout; // only the slab layout matters for the (unused) group key
  layout.slabs = 1;
  bool resolved = false;
  particle_stencil(grid, layout, x, cell, weight, resolved);
  return resolved;
}

DepositionReport deposit_force_and_coefficient(const CellStencils& stencils, const Vec3Array& force,
                                               const std::vector<double>& beta, double scale,
                                               Vec3Array& S, std::vector<double>& B) {
  return deposit<4>(stencils, {force.x.data(), force.y.data(), force.z.data(), beta.data()}, scale,
                    {S.x.data(), S.y.data(), S.z.data(), B.data()});
}

DepositionReport deposit_force(const CellStencils& stencils, const Vec3Array& force, double scale,
                               Vec3Array& S) {
  return deposit<3>(stencils, {force.x.data(), force.y.data(), force.z.data()}, scale,
                    {S.x.data(), S.y.data(), S.z.data()});
}

} // namespace elbow
