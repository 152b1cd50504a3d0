// SPDX-License-Identifier: MIT
#include "systems/broadphase.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <bit>
#include <cmath>
#include <tbb/parallel_reduce.h>

namespace elbow {
namespace {

using SlotPair = std::pair<std::uint32_t, std::uint32_t>;

// Movement allowance of each particle: `skin_steps` steps at its current speed, within
// [hi/10, hi], hi = skin_ratio R_max / 2 (a pair's skin is the sum of two allowances).
void assign_allowances(const ParticleState& state, const DemSettings& settings, double r_max,
                       std::size_t first, std::vector<double>& allowance) {
  const double hi = 0.5 * settings.skin_ratio * r_max, lo = 0.1 * hi;
  const double per_speed = settings.dt * double(settings.skin_steps);
  const std::size_t n = state.size();
  allowance.resize(n);
  for_each_slot(n - first, [&](std::size_t k) {
    const std::size_t p = first + k;
    if (settings.skin_steps == 0) {
      allowance[p] = hi;
      return;
    }
    const double vx = state.velocity.x[p], vy = state.velocity.y[p], vz = state.velocity.z[p];
    const double a = std::sqrt(vx * vx + vy * vy + vz * vz) * per_speed;
    allowance[p] = std::isfinite(a) ? std::clamp(a, lo, hi) : hi;
  });
}

// CSR of each particle's entries, ordered by partner id (insertion sort: a handful each).
void build_particle_index(std::size_t n, NeighbourList& list) {
  const std::size_t m = list.size();
  list.particle_offsets.assign(n + 1, 0);
  for (std::size_t e = 0; e < m; ++e) {
    ++list.particle_offsets[list.i[e] + 1];
    ++list.particle_offsets[list.j[e] + 1];
  }
  for (std::size_t p = 0; p < n; ++p) list.particle_offsets[p + 1] += list.particle_offsets[p];
  list.particle_entries.resize(2 * m);
  auto& fill = list.scratch.fill;
  fill.assign(list.particle_offsets.begin(), list.particle_offsets.end() - 1);
  for (std::size_t e = 0; e < m; ++e) {
    list.particle_entries[fill[list.i[e]]++] = std::uint32_t(e);
    list.particle_entries[fill[list.j[e]]++] = std::uint32_t(e);
  }
  for_each_slot(n, [&](std::size_t p) {
    auto partner = [&](std::uint32_t e) { return list.i[e] == p ? list.id_j[e] : list.id_i[e]; };
    std::uint32_t* entries = list.particle_entries.data();
    const std::size_t begin = list.particle_offsets[p], end = list.particle_offsets[p + 1];
    for (std::size_t a = begin + 1; a < end; ++a) {
      const std::uint32_t e = entries[a];
      const std::uint64_t key = partner(e);
      std::size_t b = a;
      for (; b > begin && partner(entries[b - 1]) > key; --b) entries[b] = entries[b - 1];
      entries[b] = e;
    }
  });
}

// Appends entries for slot pairs, oriented by id, with no history.
void append_entries(const ParticleProperties& props, const std::vector<SlotPair>& pairs,
                    NeighbourList& list) {
  const std::size_t m0 = list.size(), m = m0 + pairs.size();
  list.i.resize(m);
  list.j.resize(m);
  list.id_i.resize(m);
  list.id_j.resize(m);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    auto [a, b] = pairs[k];
    if (props.id[a] > props.id[b]) std::swap(a, b); // orient by id
    list.i[m0 + k] = a;
    list.j[m0 + k] = b;
    list.id_i[m0 + k] = props.id[a];
    list.id_j[m0 + k] = props.id[b];
  }
  list.tangential.resize(m);
  list.overlap.resize(m, -1.0);
  list.normal_force.resize(m, 0.0);
  list.force_on_i.resize(m);
  list.torque_on_i.resize(m);
  list.torque_on_j.resize(m);
}

// Particles appended since the last build (slots unchanged): list their pairs by a
// direct search against every particle (a handful of new particles per step). An old
// particle q may already have moved a_q since the build and may move a_q more, so the
// cut-off is R_p + R_q + a_p + 2 a_q.
void extend_with_new_particles(const ParticleState& state, const ParticleProperties& props,
                               const DemSettings& settings, NeighbourList& list) {
  const std::size_t old_n = list.reference_position.size(), n = state.size();
  const double r_max = *std::max_element(props.radius.begin(), props.radius.end());
  assign_allowances(state, settings, r_max, old_n, list.allowance);
  std::vector<SlotPair> pairs;
  for (std::size_t p = old_n; p < n; ++p) {
    const Vec3 xp = state.position.get(p);
    for (std::size_t q = 0; q < p; ++q) {
      const double reach =
          props.radius[p] + props.radius[q] + list.allowance[p] + 2.0 * list.allowance[q];
      if ((state.position.get(q) - xp).squaredNorm() < reach * reach)
        pairs.emplace_back(std::uint32_t(q), std::uint32_t(p));
    }
    list.reference_position.push_back(xp);
  }
  append_entries(props, pairs, list);
  build_particle_index(n, list);
  ++list.extensions;
}

bool list_still_valid(const ParticleState& state, const ParticleProperties& props,
                      const NeighbourList& list) {
  if (list.built_for_version != props.version || list.reference_position.size() > state.size() ||
      list.builds == 0)
    return false;
  const std::size_t n = list.reference_position.size(); // appended particles are checked later
  const double *x = state.position.x.data(), *y = state.position.y.data(), *z = state.position.z.data();
  const double *x0 = list.reference_position.x.data(), *y0 = list.reference_position.y.data(),
               *z0 = list.reference_position.z.data(), *a = list.allowance.data();
  // A count is the same whatever the split: deterministic.
  const std::size_t moved = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 4096), std::size_t(0),
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t acc) {
        for (std::size_t p = r.begin(); p != r.end(); ++p) {
          const double dx = x[p] - x0[p], dy = y[p] - y0[p], dz = z[p] - z0[p];
          // `!(<=)` also catches NaN.
          acc += !(dx * dx + dy * dy + dz * dz <= a[p] * a[p]);
        }
        return acc;
      },
      [](std::size_t u, std::size_t v) { return u + v; });
  return moved == 0;
}

// Cell keys: cells of edge h over the bounding box with one empty layer on each side,
// numbered x-major, z fastest, so a key plus a constant is a neighbouring cell and the
// three cells of a z-column are consecutive keys.
struct CellGrid {
  double x0, y0, z0, h;
  std::uint64_t ny, nz, count;
};

CellGrid cell_grid(const ParticleState& state, double h) {
  const std::size_t n = state.size();
  struct Box {
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  };
  const Vec3Array& x = state.position;
  const Box box = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 4096), Box{},
      [&](const tbb::blocked_range<std::size_t>& r, Box b) {
        for (std::size_t p = r.begin(); p != r.end(); ++p) {
          const double c[3] = {x.x[p], x.y[p], x.z[p]};
          if (!(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]))) continue;
          for (int d = 0; d < 3; ++d) b.lo[d] = std::min(b.lo[d], c[d]), b.hi[d] = std::max(b.hi[d], c[d]);
        }
        return b;
      },
      [](Box a, const Box& b) {
        for (int d = 0; d < 3; ++d) a.lo[d] = std::min(a.lo[d], b.lo[d]), a.hi[d] = std::max(a.hi[d], b.hi[d]);
        return a;
      });
  if (!(box.lo[0] <= box.hi[0])) return {0, 0, 0, h, 3, 3, 27}; // no finite position
  // Coarser cells if the grid would not fit the key (particles spread over kilometres).
  for (;;) {
    double cells[3];
    for (int d = 0; d < 3; ++d) cells[d] = std::floor((box.hi[d] - box.lo[d]) / h) + 3.0;
    if (cells[0] * cells[1] * cells[2] < 0x1p60)
      return {box.lo[0], box.lo[1], box.lo[2], h, std::uint64_t(cells[1]), std::uint64_t(cells[2]),
              std::uint64_t(cells[0] * cells[1] * cells[2])};
    h *= 2.0;
  }
}

// Stable LSD radix sort of (key, slot) by key, 11 bits per pass.
void radix_sort(std::vector<std::uint64_t>& key, std::vector<std::uint32_t>& order,
                std::vector<std::uint64_t>& key_tmp, std::vector<std::uint32_t>& order_tmp,
                std::uint64_t key_count) {
  const std::size_t n = key.size();
  key_tmp.resize(n);
  order_tmp.resize(n);
  constexpr int digit = 11;
  constexpr std::size_t radix = std::size_t(1) << digit;
  const int bits = std::bit_width(key_count);
  std::vector<std::uint32_t> count(radix);
  for (int shift = 0; shift < bits; shift += digit) {
    std::fill(count.begin(), count.end(), 0u);
    for (std::size_t k = 0; k < n; ++k) ++count[(key[k] >> shift) & (radix - 1)];
    std::uint32_t sum = 0;
    for (auto& c : count) {
      const std::uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t to = count[(key[k] >> shift) & (radix - 1)]++;
      key_tmp[to] = key[k];
      order_tmp[to] = order[k];
    }
    key.swap(key_tmp);
    order.swap(order_tmp);
  }
}

// Pairs whose gap is below a_p + a_q, each found once, in an order fixed by the slots and
// positions alone.
void find_pairs(const ParticleState& state, const ParticleProperties& props, NeighbourList& list,
                const CellGrid& grid, std::vector<SlotPair>& pairs) {
  const std::size_t n = state.size();
  auto& s = list.scratch;
  s.key.resize(n);
  s.order.resize(n);
  for_each_slot(n, [&](std::size_t p) {
    const double c[3] = {state.position.x[p], state.position.y[p], state.position.z[p]};
    std::uint64_t k = 0;
    if (std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2])) {
      const auto cx = std::uint64_t(std::floor((c[0] - grid.x0) / grid.h)) + 1;
      const auto cy = std::uint64_t(std::floor((c[1] - grid.y0) / grid.h)) + 1;
      const auto cz = std::uint64_t(std::floor((c[2] - grid.z0) / grid.h)) + 1;
      k = (cx * grid.ny + cy) * grid.nz + cz;
    } // a non-finite particle goes to the empty corner cell 0 (the guard reports it)
    s.key[p] = k;
    s.order[p] = std::uint32_t(p);
  });
  radix_sort(s.key, s.order, s.key_tmp, s.order_tmp, grid.count);
  s.x.resize(n);
  s.y.resize(n);
  s.z.resize(n);
  s.reach.resize(n);
  for_each_slot(n, [&](std::size_t k) {
    const std::uint32_t p = s.order[k];
    s.x[k] = state.position.x[p];
    s.y[k] = state.position.y[p];
    s.z[k] = state.position.z[p];
    s.reach[k] = props.radius[p] + list.allowance[p];
  });

  // Half stencil as z-columns: the own column above the particle (own cell, later in the
  // order, and z+1), and the full columns (dx, dy) = (0, 1), (1, -1), (1, 0), (1, 1).
  const std::int64_t ny = std::int64_t(grid.ny), nz = std::int64_t(grid.nz);
  // Key offsets of the bottom cell (dz = -1) of each full column.
  const std::uint64_t column[4] = {std::uint64_t(nz - 1),            // (0, 1)
                                   std::uint64_t((ny - 1) * nz - 1), // (1, -1)
                                   std::uint64_t(ny * nz - 1),       // (1, 0)
                                   std::uint64_t((ny + 1) * nz - 1)};// (1, 1)
  constexpr std::size_t chunk = 512;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  s.found.resize(std::max(s.found.size(), chunks));
  const std::uint64_t* key = s.key.data();
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data(), *reach = s.reach.data();
  for_each_slot(
      chunks,
      [&](std::size_t c) {
        auto& out = s.found[c];
        out.clear();
        const std::size_t k0 = c * chunk, k1 = std::min(n, k0 + chunk);
        std::size_t cursor[4];
        for (int t = 0; t < 4; ++t)
          cursor[t] = std::size_t(std::lower_bound(key, key + n, key[k0] + column[t]) - key);
        auto test = [&](std::size_t a, std::size_t b) {
          const double dx = x[b] - x[a], dy = y[b] - y[a], dz = z[b] - z[a];
          const double r = reach[a] + reach[b];
          if (dx * dx + dy * dy + dz * dz < r * r) {
            const std::uint32_t p = s.order[a], q = s.order[b];
            out.emplace_back(std::min(p, q), std::max(p, q));
          }
        };
        for (std::size_t a = k0; a < k1; ++a) {
          const std::uint64_t ka = key[a];
          if (ka == 0) continue; // non-finite position
          for (std::size_t b = a + 1; b < n && key[b] <= ka + 1; ++b) test(a, b);
          for (int t = 0; t < 4; ++t) {
            const std::uint64_t lo = ka + column[t], hi = lo + 2;
            std::size_t b = cursor[t];
            while (b < n && key[b] < lo) ++b;
            cursor[t] = b;
            for (; b < n && key[b] <= hi; ++b) test(a, b);
          }
        }
      },
      1);
  // Grouped by the lower slot (counting sort, stable): the contact loop then walks the
  // particles in storage order and touches few cache lines.
  auto& start = s.fill;
  start.assign(n + 1, 0);
  for (std::size_t c = 0; c < chunks; ++c)
    for (const SlotPair& pq : s.found[c]) ++start[pq.first + 1];
  for (std::size_t p = 0; p < n; ++p) start[p + 1] += start[p];
  pairs.resize(start[n]);
  for (std::size_t c = 0; c < chunks; ++c)
    for (const SlotPair& pq : s.found[c]) pairs[start[pq.first]++] = pq;
}

// A pair that touched at the last step, to be found again in the new list.
struct TouchingPair {
  std::uint64_t id_i, id_j;
  std::uint32_t slot_i; // valid when the slots did not change
  double overlap;
  Vec3 tangential;
};

std::vector<TouchingPair> touching_pairs(const NeighbourList& list) {
  std::vector<TouchingPair> out;
  for (std::size_t e = 0; e < list.size(); ++e)
    if (list.overlap[e] > 0.0)
      out.push_back({list.id_i[e], list.id_j[e], list.i[e], list.overlap[e], list.tangential.get(e)});
  return out;
}

// Puts each touching pair's history into its entry of the new list (found through the
// CSR of particle i, ordered by partner id).
void carry_history(const ParticleProperties& props, const std::vector<TouchingPair>& old,
                   bool same_slots, NeighbourList& list) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> slot_of_id; // sorted by id
  if (!same_slots) {
    slot_of_id.resize(props.size());
    for (std::size_t p = 0; p < props.size(); ++p) slot_of_id[p] = {props.id[p], std::uint32_t(p)};
    std::sort(slot_of_id.begin(), slot_of_id.end());
  }
  for_each_slot(old.size(), [&](std::size_t k) {
    const TouchingPair& t = old[k];
    std::uint32_t a = t.slot_i;
    if (!same_slots) {
      auto it = std::lower_bound(slot_of_id.begin(), slot_of_id.end(), std::pair{t.id_i, 0u});
      if (it == slot_of_id.end() || it->first != t.id_i) return; // removed
      a = it->second;
    }
    for (auto k = list.particle_offsets[a]; k < list.particle_offsets[a + 1]; ++k) {
      const std::uint32_t e = list.particle_entries[k];
      if (list.id_i[e] == t.id_i && list.id_j[e] == t.id_j) {
        list.tangential.set(e, t.tangential);
        list.overlap[e] = t.overlap;
        return;
      }
    }
  });
}

void rebuild(const ParticleState& state, const ParticleProperties& props,
             const DemSettings& settings, NeighbourList& list) {
  const std::size_t n = state.size();
  const std::vector<TouchingPair> old = touching_pairs(list);
  const bool same_slots = list.built_for_version == props.version && list.builds > 0;

  const double r_max = n ? *std::max_element(props.radius.begin(), props.radius.end()) : 0.0;
  assign_allowances(state, settings, r_max, 0, list.allowance);
  list.max_allowance = n ? *std::max_element(list.allowance.begin(), list.allowance.end()) : 0.0;
  list.reference_position = state.position;
  list.built_for_version = props.version;
  ++list.builds;

  std::vector<SlotPair> pairs;
  if (n >= 2) {
    const CellGrid grid = cell_grid(state, std::max(2.0 * (r_max + list.max_allowance), 1e-300));
    list.cell_size = grid.h;
    find_pairs(state, props, list, grid, pairs);
  }
  list.i.clear();
  list.j.clear();
  list.id_i.clear();
  list.id_j.clear();
  list.tangential.clear();
  list.overlap.clear();
  list.normal_force.clear();
  list.force_on_i.clear();
  list.torque_on_i.clear();
  list.torque_on_j.clear();
  append_entries(props, pairs, list);
  build_particle_index(n, list);
  carry_history(props, old, same_slots, list);
}

} // namespace

void broadphase(const ParticleState& state, const ParticleProperties& props,
                const DemSettings& settings, NeighbourList& list) {
  if (list_still_valid(state, props, list)) {
    if (list.reference_position.size() < state.size())
      extend_with_new_particles(state, props, settings, list);
    return;
  }
  rebuild(state, props, settings, list);
}

} // namespace elbow
