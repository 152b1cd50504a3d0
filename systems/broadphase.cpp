// SPDX-License-Identifier: MIT
#include "systems/broadphase.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <bit>
#include <cmath>

namespace elbow {
namespace {

using SlotPair = std::pair<std::uint32_t, std::uint32_t>;

// Movement allowance of each particle: `skin_steps` steps at its current speed, within
// [hi/10, hi], hi = skin_ratio R_max / 2 (a pair's skin is the sum of two allowances).
void assign_allowances(const ParticleState& state, const DemSettings& settings, double r_max,
                       std::size_t first, std::vector<double>& allowance) {
  const ParallelPolicy& par = settings.parallel;
  const double hi = 0.5 * settings.skin_ratio * r_max, lo = 0.1 * hi;
  const double per_speed = settings.dt * double(settings.skin_steps);
  const std::size_t n = state.size();
  allowance.resize(n);
  for_each_slot(par, n - first, [&](std::size_t k) {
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

// Rebuilds the rows with `pairs` added to both partners' rows, keeping the existing entries
// and their history; each row ends up ordered by partner id.
void insert_pairs(const ParallelPolicy& par, const ParticleProperties& props,
                  const std::vector<SlotPair>& pairs, NeighbourList& list) {
  const std::size_t n = props.size();
  const std::size_t old_rows = list.offsets.empty() ? 0 : list.offsets.size() - 1;
  auto& s = list.scratch;
  s.offsets.assign(n + 1, 0);
  for (std::size_t p = 0; p < old_rows; ++p)
    s.offsets[p + 1] = list.offsets[p + 1] - list.offsets[p];
  for (const auto& [a, b] : pairs)
    ++s.offsets[a + 1], ++s.offsets[b + 1];
  for (std::size_t p = 0; p < n; ++p)
    s.offsets[p + 1] += s.offsets[p];
  const std::size_t total = s.offsets[n];
  s.partner.resize(total);
  s.partner_id.resize(total);
  s.tangential.resize(total);
  s.overlap.resize(total);
  s.fill.assign(s.offsets.begin(), s.offsets.end() - 1);
  for (std::size_t p = 0; p < old_rows; ++p)
    for (auto k = list.offsets[p]; k < list.offsets[p + 1]; ++k) {
      const std::uint32_t t = s.fill[p]++;
      s.partner[t] = list.partner[k];
      s.partner_id[t] = list.partner_id[k];
      s.tangential.set(t, list.tangential.get(k));
      s.overlap[t] = list.overlap[k];
    }
  auto add = [&](std::uint32_t owner, std::uint32_t other) {
    const std::uint32_t t = s.fill[owner]++;
    s.partner[t] = other;
    s.partner_id[t] = props.id[other];
    s.tangential.set(t, Vec3::Zero());
    s.overlap[t] = -1.0;
  };
  for (const auto& [a, b] : pairs)
    add(a, b), add(b, a);
  // Order each row by partner id (insertion sort: rows are short and mostly sorted).
  for_each_slot(par, n, [&](std::size_t p) {
    for (std::size_t k = s.offsets[p] + 1; k < s.offsets[p + 1]; ++k) {
      const std::uint64_t id = s.partner_id[k];
      if (s.partner_id[k - 1] <= id) continue;
      const std::uint32_t q = s.partner[k];
      const Vec3 t = s.tangential.get(k);
      const double o = s.overlap[k];
      std::size_t j = k;
      for (; j > s.offsets[p] && s.partner_id[j - 1] > id; --j) {
        s.partner[j] = s.partner[j - 1];
        s.partner_id[j] = s.partner_id[j - 1];
        s.tangential.set(j, s.tangential.get(j - 1));
        s.overlap[j] = s.overlap[j - 1];
      }
      s.partner[j] = q;
      s.partner_id[j] = id;
      s.tangential.set(j, t);
      s.overlap[j] = o;
    }
  });
  list.offsets.swap(s.offsets);
  list.partner.swap(s.partner);
  list.partner_id.swap(s.partner_id);
  std::swap(list.tangential, s.tangential);
  list.overlap.swap(s.overlap);
  list.row_id = props.id;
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
  insert_pairs(settings.parallel, props, pairs, list);
  ++list.extensions;
}

bool list_still_valid(const ParallelPolicy& par, const ParticleState& state,
                      const ParticleProperties& props, const NeighbourList& list) {
  if (list.built_for_version != props.version || list.reference_position.size() > state.size() ||
      list.builds == 0)
    return false;
  const std::size_t n = list.reference_position.size(); // appended particles are checked later
  const double *x = state.position.x.data(), *y = state.position.y.data(),
               *z = state.position.z.data();
  const double *x0 = list.reference_position.x.data(), *y0 = list.reference_position.y.data(),
               *z0 = list.reference_position.z.data(), *a = list.allowance.data();
  // A count is the same whatever the split: deterministic.
  const std::size_t moved = reduce_range(
      par, n, std::size_t(0),
      [&](std::size_t begin, std::size_t end, std::size_t acc) {
        for (std::size_t p = begin; p != end; ++p) {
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

CellGrid cell_grid(const ParallelPolicy& par, const ParticleState& state, double h) {
  const std::size_t n = state.size();
  struct Box {
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  };
  const Vec3Array& x = state.position;
  const Box box = reduce_range(
      par, n, Box{},
      [&](std::size_t begin, std::size_t end, Box b) {
        for (std::size_t p = begin; p != end; ++p) {
          const double c[3] = {x.x[p], x.y[p], x.z[p]};
          if (!(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]))) continue;
          for (int d = 0; d < 3; ++d)
            b.lo[d] = std::min(b.lo[d], c[d]), b.hi[d] = std::max(b.hi[d], c[d]);
        }
        return b;
      },
      [](Box a, const Box& b) {
        for (int d = 0; d < 3; ++d)
          a.lo[d] = std::min(a.lo[d], b.lo[d]), a.hi[d] = std::max(a.hi[d], b.hi[d]);
        return a;
      });
  if (!(box.lo[0] <= box.hi[0])) return {0, 0, 0, h, 3, 3, 27}; // no finite position
  // Coarser cells if the grid would not fit the key (particles spread over kilometres).
  for (;;) {
    double cells[3];
    for (int d = 0; d < 3; ++d)
      cells[d] = std::floor((box.hi[d] - box.lo[d]) / h) + 3.0;
    if (cells[0] * cells[1] * cells[2] < 0x1p60)
      return {box.lo[0],
              box.lo[1],
              box.lo[2],
              h,
              std::uint64_t(cells[1]),
              std::uint64_t(cells[2]),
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
    for (std::size_t k = 0; k < n; ++k)
      ++count[(key[k] >> shift) & (radix - 1)];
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
void find_pairs(const ParallelPolicy& par, const ParticleState& state,
                const ParticleProperties& props, NeighbourList& list, const CellGrid& grid,
                std::vector<SlotPair>& pairs) {
  const std::size_t n = state.size();
  auto& s = list.scratch;
  s.key.resize(n);
  s.order.resize(n);
  for_each_slot(par, n, [&](std::size_t p) {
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
  for_each_slot(par, n, [&](std::size_t k) {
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
  const std::uint64_t column[4] = {std::uint64_t(nz - 1),             // (0, 1)
                                   std::uint64_t((ny - 1) * nz - 1),  // (1, -1)
                                   std::uint64_t(ny * nz - 1),        // (1, 0)
                                   std::uint64_t((ny + 1) * nz - 1)}; // (1, 1)
  constexpr std::size_t chunk = 512;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  s.found.resize(std::max(s.found.size(), chunks));
  const std::uint64_t* key = s.key.data();
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data(), *reach = s.reach.data();
  for_each_slot(
      par, chunks,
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
          for (std::size_t b = a + 1; b < n && key[b] <= ka + 1; ++b)
            test(a, b);
          for (int t = 0; t < 4; ++t) {
            const std::uint64_t lo = ka + column[t], hi = lo + 2;
            std::size_t b = cursor[t];
            while (b < n && key[b] < lo)
              ++b;
            cursor[t] = b;
            for (; b < n && key[b] <= hi; ++b)
              test(a, b);
          }
        }
      },
      chunk);
  pairs.clear();
  for (std::size_t c = 0; c < chunks; ++c)
    pairs.insert(pairs.end(), s.found[c].begin(), s.found[c].end());
}

// An entry that touched at the last step, to be found again in the new rows.
struct TouchingEntry {
  std::uint64_t owner_id, partner_id;
  std::uint32_t owner_slot; // valid when the slots did not change
  double overlap;
  Vec3 tangential;
};

std::vector<TouchingEntry> entries_in_contact(const NeighbourList& list) {
  std::vector<TouchingEntry> out;
  const std::size_t rows = list.offsets.empty() ? 0 : list.offsets.size() - 1;
  for (std::size_t p = 0; p < rows; ++p)
    for (auto k = list.offsets[p]; k < list.offsets[p + 1]; ++k)
      if (list.overlap[k] > 0.0)
        out.push_back({list.row_id[p], list.partner_id[k], std::uint32_t(p), list.overlap[k],
                       list.tangential.get(k)});
  return out;
}

// Puts each touching entry's history into its entry of the new rows (the owner's row is
// ordered by partner id).
void carry_history(const ParallelPolicy& par, const ParticleProperties& props,
                   const std::vector<TouchingEntry>& old, bool same_slots, NeighbourList& list) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> slot_of_id; // sorted by id
  if (!same_slots) {
    slot_of_id.resize(props.size());
    for (std::size_t p = 0; p < props.size(); ++p)
      slot_of_id[p] = {props.id[p], std::uint32_t(p)};
    std::sort(slot_of_id.begin(), slot_of_id.end());
  }
  for_each_slot(par, old.size(), [&](std::size_t k) {
    const TouchingEntry& t = old[k];
    std::uint32_t a = t.owner_slot;
    if (!same_slots) {
      auto it = std::lower_bound(slot_of_id.begin(), slot_of_id.end(), std::pair{t.owner_id, 0u});
      if (it == slot_of_id.end() || it->first != t.owner_id) return; // removed
      a = it->second;
    }
    const auto begin = list.partner_id.begin() + list.offsets[a],
               end = list.partner_id.begin() + list.offsets[a + 1];
    const auto it = std::lower_bound(begin, end, t.partner_id);
    if (it == end || *it != t.partner_id) return;
    const std::size_t e = std::size_t(it - list.partner_id.begin());
    list.tangential.set(e, t.tangential);
    list.overlap[e] = t.overlap;
  });
}

void rebuild(const ParticleState& state, const ParticleProperties& props,
             const DemSettings& settings, NeighbourList& list) {
  const std::size_t n = state.size();
  const std::vector<TouchingEntry> old = entries_in_contact(list);
  const bool same_slots = list.built_for_version == props.version && list.builds > 0;

  const double r_max = n ? *std::max_element(props.radius.begin(), props.radius.end()) : 0.0;
  assign_allowances(state, settings, r_max, 0, list.allowance);
  const double a_max = n ? *std::max_element(list.allowance.begin(), list.allowance.end()) : 0.0;
  list.reference_position = state.position;
  list.built_for_version = props.version;
  ++list.builds;

  std::vector<SlotPair> pairs;
  if (n >= 2) {
    const CellGrid grid =
        cell_grid(settings.parallel, state, std::max(2.0 * (r_max + a_max), 1e-300));
    find_pairs(settings.parallel, state, props, list, grid, pairs);
  }
  list.offsets.clear();
  list.partner.clear();
  list.partner_id.clear();
  list.tangential.clear();
  list.overlap.clear();
  insert_pairs(settings.parallel, props, pairs, list);
  carry_history(settings.parallel, props, old, same_slots, list);
}

// Rows removed since the list was made (particles out of the outlet), the others in their
// order, perhaps new ones appended: the list stays valid for the rest, so the removed rows and
// the entries naming them are dropped and the slots renumbered instead of a rebuild (a
// conveying line loses a particle every few tens of steps). The survivors keep their reference
// positions and allowances, so every pair that can touch is still listed; each row stays
// ordered by partner id, and the touching entries keep their history. False (and the list
// untouched) when the rows changed any other way, e.g. reordered.
bool drop_removed_rows(const ParticleProperties& props, NeighbourList& list) {
  const std::size_t m = list.row_id.size(), n = props.size();
  if (list.builds == 0 || list.built_for_version == props.version || m == 0 ||
      list.offsets.size() != m + 1 || list.reference_position.size() != m ||
      list.allowance.size() < m)
    return false;
  // Old row k goes to slot new_slot[k] (-1: removed). Slots are matched in order; whatever
  // is left at the end must be new (an id above every old row's: ids grow with insertion).
  std::vector<std::int64_t> new_slot(m, -1);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < m; ++k)
    if (kept < n && props.id[kept] == list.row_id[k]) new_slot[k] = std::int64_t(kept++);
  if (kept == m) return false; // nothing removed: another kind of change
  const std::uint64_t newest_old = *std::max_element(list.row_id.begin(), list.row_id.end());
  for (std::size_t q = kept; q < n; ++q)
    if (props.id[q] <= newest_old) return false;
  auto& s = list.scratch;
  s.offsets.assign(kept + 1, 0);
  s.partner.clear();
  s.partner_id.clear();
  s.tangential.clear();
  s.overlap.clear();
  for (std::size_t k = 0; k < m; ++k) {
    if (new_slot[k] < 0) continue;
    for (auto e = list.offsets[k]; e < list.offsets[k + 1]; ++e) {
      const std::int64_t q = new_slot[list.partner[e]];
      if (q < 0) continue;
      s.partner.push_back(std::uint32_t(q));
      s.partner_id.push_back(list.partner_id[e]);
      s.tangential.push_back(list.tangential.get(e));
      s.overlap.push_back(list.overlap[e]);
    }
    s.offsets[std::size_t(new_slot[k]) + 1] = std::uint32_t(s.partner.size());
  }
  Vec3Array reference;
  std::vector<double> allowance;
  std::vector<std::uint64_t> row_id;
  allowance.reserve(kept);
  row_id.reserve(kept);
  for (std::size_t k = 0; k < m; ++k) {
    if (new_slot[k] < 0) continue;
    reference.push_back(list.reference_position.get(k));
    allowance.push_back(list.allowance[k]);
    row_id.push_back(list.row_id[k]);
  }
  list.offsets.swap(s.offsets);
  list.partner.swap(s.partner);
  list.partner_id.swap(s.partner_id);
  std::swap(list.tangential, s.tangential);
  list.overlap.swap(s.overlap);
  list.reference_position = std::move(reference);
  list.allowance = std::move(allowance);
  list.row_id = std::move(row_id);
  list.built_for_version = props.version;
  return true;
}

} // namespace

void broadphase(const ParticleState& state, const ParticleProperties& props,
                const DemSettings& settings, NeighbourList& list) {
  drop_removed_rows(props, list);
  if (list_still_valid(settings.parallel, state, props, list)) {
    if (list.reference_position.size() < state.size())
      extend_with_new_particles(state, props, settings, list);
    return;
  }
  rebuild(state, props, settings, list);
}

} // namespace elbow
