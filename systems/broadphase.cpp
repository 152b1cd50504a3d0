// SPDX-License-Identifier: MIT
#include "systems/broadphase.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <cmath>
#include <tbb/enumerable_thread_specific.h>

namespace elbow {
namespace {

struct CellKey {
  std::int64_t x, y, z;
  auto operator<=>(const CellKey&) const = default;
};

} // namespace

void broadphase(const ParticleState& state, const ParticleProperties& props,
                NeighbourPairs& pairs) {
  const std::size_t n = state.size();
  pairs.i.clear();
  pairs.j.clear();
  if (n < 2) return;
  const double r_max = *std::max_element(props.radius.begin(), props.radius.end());
  const double h = 2.0 * r_max;
  pairs.cell_size = h;
  auto key_of = [&](std::size_t p) {
    return CellKey{std::int64_t(std::floor(state.position.x[p] / h)),
                   std::int64_t(std::floor(state.position.y[p] / h)),
                   std::int64_t(std::floor(state.position.z[p] / h))};
  };
  std::vector<std::pair<CellKey, std::uint32_t>> sorted(n);
  for (std::size_t p = 0; p < n; ++p) sorted[p] = {key_of(p), std::uint32_t(p)};
  std::sort(sorted.begin(), sorted.end());

  // Per particle, its overlapping partners with larger slot; gathered in slot order.
  std::vector<std::vector<std::uint32_t>> partners(n);
  for_each_slot(n, [&](std::size_t p) {
    const CellKey k = key_of(p);
    const Vec3 xp = state.position.get(p);
    auto& out = partners[p];
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const CellKey c{k.x + dx, k.y + dy, k.z + dz};
          auto it = std::lower_bound(sorted.begin(), sorted.end(), c,
                                     [](const auto& e, const CellKey& v) { return e.first < v; });
          for (; it != sorted.end() && it->first == c; ++it) {
            const std::uint32_t q = it->second;
            if (q <= p) continue;
            const double reach = props.radius[p] + props.radius[q];
            if ((state.position.get(q) - xp).squaredNorm() < reach * reach) out.push_back(q);
          }
        }
    std::sort(out.begin(), out.end());
  });
  for (std::size_t p = 0; p < n; ++p)
    for (auto q : partners[p]) {
      pairs.i.push_back(std::uint32_t(p));
      pairs.j.push_back(q);
    }
}

} // namespace elbow
