// SPDX-License-Identifier: MIT
#include "systems/broadphase.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <cmath>
#include <tbb/parallel_reduce.h>

namespace elbow {
namespace {

struct Cell {
  std::int64_t x, y, z;
  bool operator==(const Cell&) const = default;
};

std::uint64_t cell_hash(const Cell& c) {
  return (std::uint64_t(c.x) * 73856093ULL) ^ (std::uint64_t(c.y) * 19349663ULL) ^
         (std::uint64_t(c.z) * 83492791ULL);
}

bool list_still_valid(const ParticleState& state, const ParticleProperties& props,
                      const NeighbourList& list) {
  if (list.built_for_version != props.version || list.reference_position.size() != state.size())
    return false;
  const std::size_t n = state.size();
  // Max displacement: a max is the same whatever the split, so this is deterministic.
  const double max_sq = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 4096), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double acc) {
        for (std::size_t p = r.begin(); p != r.end(); ++p) {
          const double dx = state.position.x[p] - list.reference_position.x[p];
          const double dy = state.position.y[p] - list.reference_position.y[p];
          const double dz = state.position.z[p] - list.reference_position.z[p];
          acc = std::max(acc, dx * dx + dy * dy + dz * dz);
        }
        return acc;
      },
      [](double a, double b) { return std::max(a, b); });
  const double half_skin = 0.5 * list.skin;
  return max_sq <= half_skin * half_skin;
}

} // namespace

void broadphase(const ParticleState& state, const ParticleProperties& props,
                const DemSettings& settings, NeighbourList& list) {
  const std::size_t n = state.size();
  if (list_still_valid(state, props, list)) return;

  NeighbourList fresh;
  fresh.builds = list.builds + 1;
  fresh.built_for_version = props.version;
  fresh.reference_position = state.position;
  const double r_max = n ? *std::max_element(props.radius.begin(), props.radius.end()) : 0.0;
  fresh.skin = settings.skin_ratio * r_max;
  const double h = 2.0 * r_max + fresh.skin;
  fresh.cell_size = h;

  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (n >= 2) {
    // Spatial hash with a counting sort: bucket b holds slots sorted[start[b]..start[b+1]).
    std::size_t buckets = 1;
    while (buckets < 2 * n) buckets <<= 1;
    const std::uint64_t mask = buckets - 1;
    std::vector<Cell> cell(n);
    std::vector<std::uint32_t> start(buckets + 1, 0), sorted(n);
    for_each_slot(n, [&](std::size_t p) {
      cell[p] = {std::int64_t(std::floor(state.position.x[p] / h)),
                 std::int64_t(std::floor(state.position.y[p] / h)),
                 std::int64_t(std::floor(state.position.z[p] / h))};
    });
    for (std::size_t p = 0; p < n; ++p) ++start[(cell_hash(cell[p]) & mask) + 1];
    for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t p = 0; p < n; ++p) sorted[fill[cell_hash(cell[p]) & mask]++] = std::uint32_t(p);
    }
    // Pairs per chunk of slots, concatenated in chunk order (deterministic).
    constexpr std::size_t chunk = 256;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found(chunks);
    for_each_slot(
        chunks,
        [&](std::size_t c) {
          auto& out = found[c];
          for (std::size_t p = c * chunk; p < std::min(n, (c + 1) * chunk); ++p) {
            const double xp = state.position.x[p], yp = state.position.y[p], zp = state.position.z[p];
            for (std::int64_t dx = -1; dx <= 1; ++dx)
              for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dz = -1; dz <= 1; ++dz) {
                  const Cell nc{cell[p].x + dx, cell[p].y + dy, cell[p].z + dz};
                  const std::uint64_t b = cell_hash(nc) & mask;
                  for (std::uint32_t k = start[b]; k < start[b + 1]; ++k) {
                    const std::uint32_t q = sorted[k];
                    if (q <= p || !(cell[q] == nc)) continue;
                    const double reach = props.radius[p] + props.radius[q] + fresh.skin;
                    const double ex = state.position.x[q] - xp, ey = state.position.y[q] - yp,
                                 ez = state.position.z[q] - zp;
                    if (ex * ex + ey * ey + ez * ez < reach * reach)
                      out.emplace_back(std::uint32_t(p), q);
                  }
                }
          }
          std::sort(out.begin(), out.end());
        },
        1);
    for (auto& f : found) pairs.insert(pairs.end(), f.begin(), f.end());
  }

  const std::size_t m = pairs.size();
  fresh.i.resize(m);
  fresh.j.resize(m);
  fresh.id_i.resize(m);
  fresh.id_j.resize(m);
  for (std::size_t e = 0; e < m; ++e) {
    auto [a, b] = pairs[e];
    if (props.id[a] > props.id[b]) std::swap(a, b); // orient by id
    fresh.i[e] = a;
    fresh.j[e] = b;
    fresh.id_i[e] = props.id[a];
    fresh.id_j[e] = props.id[b];
  }
  fresh.tangential.resize(m);
  fresh.overlap.assign(m, -1.0);
  fresh.normal_force.assign(m, 0.0);
  fresh.force_on_i.resize(m);
  fresh.torque_on_i.resize(m);
  fresh.torque_on_j.resize(m);

  // Carry tangential history of pairs that are in contact over from the old list.
  if (list.size() > 0) {
    std::vector<std::uint32_t> old_index;
    for (std::size_t e = 0; e < list.size(); ++e)
      if (list.overlap[e] > 0.0) old_index.push_back(std::uint32_t(e));
    auto key = [](std::uint64_t a, std::uint64_t b) { return std::pair{a, b}; };
    std::sort(old_index.begin(), old_index.end(), [&](auto a, auto b) {
      return key(list.id_i[a], list.id_j[a]) < key(list.id_i[b], list.id_j[b]);
    });
    for_each_slot(m, [&](std::size_t e) {
      const auto k = key(fresh.id_i[e], fresh.id_j[e]);
      auto it = std::lower_bound(old_index.begin(), old_index.end(), k, [&](std::uint32_t o, const auto& v) {
        return key(list.id_i[o], list.id_j[o]) < v;
      });
      if (it != old_index.end() && key(list.id_i[*it], list.id_j[*it]) == k) {
        fresh.tangential.set(e, list.tangential.get(*it));
        fresh.overlap[e] = list.overlap[*it];
      }
    });
  }

  // CSR of each particle's entries, ordered by partner id.
  fresh.particle_offsets.assign(n + 1, 0);
  for (std::size_t e = 0; e < m; ++e) {
    ++fresh.particle_offsets[fresh.i[e] + 1];
    ++fresh.particle_offsets[fresh.j[e] + 1];
  }
  for (std::size_t p = 0; p < n; ++p) fresh.particle_offsets[p + 1] += fresh.particle_offsets[p];
  fresh.particle_entries.resize(2 * m);
  {
    std::vector<std::uint32_t> fill(fresh.particle_offsets.begin(), fresh.particle_offsets.end() - 1);
    for (std::size_t e = 0; e < m; ++e) {
      fresh.particle_entries[fill[fresh.i[e]]++] = std::uint32_t(e);
      fresh.particle_entries[fill[fresh.j[e]]++] = std::uint32_t(e);
    }
  }
  for_each_slot(n, [&](std::size_t p) {
    auto partner = [&](std::uint32_t e) { return fresh.i[e] == p ? fresh.id_j[e] : fresh.id_i[e]; };
    std::sort(fresh.particle_entries.begin() + fresh.particle_offsets[p],
              fresh.particle_entries.begin() + fresh.particle_offsets[p + 1],
              [&](std::uint32_t a, std::uint32_t b) { return partner(a) < partner(b); });
  });
  list = std::move(fresh);
}

} // namespace elbow
