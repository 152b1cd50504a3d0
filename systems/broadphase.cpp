// SPDX-License-Identifier: MIT
#include "systems/broadphase.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <cmath>
#include <tbb/parallel_reduce.h>

namespace elbow {
namespace {

// The 13 neighbour cells "after" a cell in (z, y, x) order.
constexpr std::int64_t half_stencil[13][3] = {
    {1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},  {-1, -1, 1}, {0, -1, 1}, {1, -1, 1},
    {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},  {-1, 1, 1}, {0, 1, 1},   {1, 1, 1}};

// CSR of each particle's entries, ordered by partner id.
void build_particle_index(std::size_t n, NeighbourList& list) {
  const std::size_t m = list.size();
  list.particle_offsets.assign(n + 1, 0);
  for (std::size_t e = 0; e < m; ++e) {
    ++list.particle_offsets[list.i[e] + 1];
    ++list.particle_offsets[list.j[e] + 1];
  }
  for (std::size_t p = 0; p < n; ++p) list.particle_offsets[p + 1] += list.particle_offsets[p];
  list.particle_entries.resize(2 * m);
  std::vector<std::uint32_t> fill(list.particle_offsets.begin(), list.particle_offsets.end() - 1);
  for (std::size_t e = 0; e < m; ++e) {
    list.particle_entries[fill[list.i[e]]++] = std::uint32_t(e);
    list.particle_entries[fill[list.j[e]]++] = std::uint32_t(e);
  }
  for_each_slot(n, [&](std::size_t p) {
    auto partner = [&](std::uint32_t e) { return list.i[e] == p ? list.id_j[e] : list.id_i[e]; };
    std::sort(list.particle_entries.begin() + list.particle_offsets[p],
              list.particle_entries.begin() + list.particle_offsets[p + 1],
              [&](std::uint32_t a, std::uint32_t b) { return partner(a) < partner(b); });
  });
}

// Appends entries for pairs (p, q), oriented by id, with no history.
void append_entries(const ParticleProperties& props,
                    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                    NeighbourList& list) {
  for (auto [a, b] : pairs) {
    if (props.id[a] > props.id[b]) std::swap(a, b); // orient by id
    list.i.push_back(a);
    list.j.push_back(b);
    list.id_i.push_back(props.id[a]);
    list.id_j.push_back(props.id[b]);
    list.tangential.push_back(Vec3::Zero());
    list.overlap.push_back(-1.0);
    list.normal_force.push_back(0.0);
    list.force_on_i.push_back(Vec3::Zero());
    list.torque_on_i.push_back(Vec3::Zero());
    list.torque_on_j.push_back(Vec3::Zero());
  }
}

// Particles appended since the last build (slots unchanged): list their pairs by a
// direct search against every particle (a handful of new particles per step). The
// cut-off uses twice the skin: an old particle may already have moved skin/2 one way
// since the build and may move skin/2 the other way before the next one.
void extend_with_new_particles(const ParticleState& state, const ParticleProperties& props,
                               NeighbourList& list) {
  const std::size_t old_n = list.reference_position.size(), n = state.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t p = old_n; p < n; ++p) {
    const Vec3 xp = state.position.get(p);
    for (std::size_t q = 0; q < p; ++q) {
      const double reach = props.radius[p] + props.radius[q] + 2.0 * list.skin;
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
  if (list_still_valid(state, props, list)) {
    if (list.reference_position.size() < n) extend_with_new_particles(state, props, list);
    return;
  }

  NeighbourList fresh;
  fresh.builds = list.builds + 1;
  fresh.extensions = list.extensions;
  fresh.built_for_version = props.version;
  fresh.reference_position = state.position;
  const double r_max = n ? *std::max_element(props.radius.begin(), props.radius.end()) : 0.0;
  fresh.skin = settings.skin_ratio * r_max;
  const double h = 2.0 * r_max + fresh.skin;
  fresh.cell_size = h;

  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (n >= 2) {
    // Spatial hash with a counting sort: bucket b holds slots sorted[start[b]..start[b+1]).
    // Cells are packed into one 64-bit key (21 bits per axis), so a neighbour cell's key
    // is the particle's key plus a constant and a cell test is one comparison.
    std::size_t buckets = 1;
    int bits = 0;
    while (buckets < 2 * n) buckets <<= 1, ++bits;
    const int shift = 64 - std::max(bits, 1);
    auto bucket_of = [&](std::uint64_t key) {
      return bits == 0 ? std::uint64_t(0) : (key * 0x9E3779B97F4A7C15ULL) >> shift;
    };
    constexpr std::int64_t bias = std::int64_t(1) << 20;
    std::vector<std::uint64_t> key(n), sorted_key(n);
    std::vector<std::uint32_t> start(buckets + 1, 0), sorted(n);
    for_each_slot(n, [&](std::size_t p) {
      const auto axis = [&](double x) { return std::uint64_t(std::int64_t(std::floor(x / h)) + bias); };
      key[p] = (axis(state.position.x[p]) << 42) | (axis(state.position.y[p]) << 21) |
               axis(state.position.z[p]);
    });
    for (std::size_t p = 0; p < n; ++p) ++start[bucket_of(key[p]) + 1];
    for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t p = 0; p < n; ++p) {
        const std::uint32_t k = fill[bucket_of(key[p])]++;
        sorted[k] = std::uint32_t(p);
        sorted_key[k] = key[p];
      }
    }
    // Half stencil: the own cell (partners with a larger slot) and the 13 cells "after" it,
    // so each pair is found once. Key offsets of those cells:
    std::uint64_t offset[14];
    offset[0] = 0;
    for (int t = 0; t < 13; ++t)
      offset[t + 1] = std::uint64_t(half_stencil[t][0] * (std::int64_t(1) << 42) +
                                    half_stencil[t][1] * (std::int64_t(1) << 21) +
                                    half_stencil[t][2]);
    // Pairs per chunk of slots, concatenated in chunk order (deterministic).
    constexpr std::size_t chunk = 256;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found(chunks);
    const double skin = fresh.skin;
    for_each_slot(
        chunks,
        [&](std::size_t c) {
          auto& out = found[c];
          for (std::size_t p = c * chunk; p < std::min(n, (c + 1) * chunk); ++p) {
            const double xp = state.position.x[p], yp = state.position.y[p], zp = state.position.z[p];
            const double rp = props.radius[p] + skin;
            for (int t = 0; t < 14; ++t) {
              const std::uint64_t nk = key[p] + offset[t];
              const std::uint64_t b = bucket_of(nk);
              for (std::uint32_t k = start[b]; k < start[b + 1]; ++k) {
                if (sorted_key[k] != nk) continue;
                const std::uint32_t q = sorted[k];
                if (t == 0 && q <= p) continue;
                const double reach = rp + props.radius[q];
                const double ex = state.position.x[q] - xp, ey = state.position.y[q] - yp,
                             ez = state.position.z[q] - zp;
                if (ex * ex + ey * ey + ez * ez < reach * reach)
                  out.emplace_back(std::min(std::uint32_t(p), q), std::max(std::uint32_t(p), q));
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

  build_particle_index(n, fresh);
  list = std::move(fresh);
}

} // namespace elbow
