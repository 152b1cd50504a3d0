// SPDX-License-Identifier: MIT
// The conservative map from cell momentum sources to the face momentum equations
// (components/fluid_grid.hpp, FaceSourceMap; docs/gas.md, "Momentum sources on faces").
#include "systems/gas/gas_grid.hpp"
#include <vector>

namespace elbow {

void build_face_source_map(FluidGrid& g) {
  const std::size_t n = g.n_cells;
  FaceSourceMap& map = g.source_map;
  for (int a = 0; a < 3; ++a) {
    // the active a-faces of cell q: its own minus face and its plus neighbour's
    auto readers = [&](std::int32_t q, std::int32_t out[2]) {
      int k = 0;
      if (g.active[a][q]) out[k++] = q;
      const std::int32_t p = g.nb[dir_plus(a)][q];
      if (p >= 0 && g.active[a][p]) out[k++] = p;
      return k;
    };
    std::vector<std::vector<std::pair<std::int32_t, double>>> lists(n);
    map.redirected[a] = map.unreachable[a] = 0;
    for (std::size_t c = 0; c < g.n_fluid; ++c) {
      const std::int32_t q = std::int32_t(c);
      std::int32_t faces[2];
      int k = readers(q, faces);
      if (k == 0) {
        // a sliver with no active a-face: the nearest cell (6-neighbourhood, then theirs)
        // that has one, the fullest first (ties: lowest index), so the share moves into the
        // pipe, not along a wall line whose a-faces all lie in the wall
        std::int32_t found = -1;
        std::vector<std::int32_t> ring{q}, next;
        for (int depth = 0; depth < 2 && found < 0; ++depth) {
          next.clear();
          for (std::int32_t r : ring)
            for (int d = 0; d < 6; ++d) {
              const std::int32_t t = g.nb[d][r];
              if (t < 0 || std::size_t(t) >= g.n_fluid || t == q) continue;
              next.push_back(t);
              if (readers(t, faces) == 0) continue;
              if (found < 0 || g.volume_fraction[t] > g.volume_fraction[found] ||
                  (g.volume_fraction[t] == g.volume_fraction[found] && t < found))
                found = t;
            }
          ring.swap(next);
        }
        if (found < 0) {
          ++map.unreachable[a];
          continue;
        }
        ++map.redirected[a];
        k = readers(found, faces);
      }
      const double w = g.volume_fraction[c] / double(k);
      for (int j = 0; j < k; ++j)
        lists[std::size_t(faces[j])].push_back({q, w});
    }
    map.offset[a].assign(n + 1, 0);
    map.cell[a].clear();
    map.weight[a].clear();
    for (std::size_t f = 0; f < n; ++f) {
      for (const auto& [q, w] : lists[f]) {
        map.cell[a].push_back(q);
        map.weight[a].push_back(w);
      }
      map.offset[a][f + 1] = std::uint32_t(map.cell[a].size());
    }
  }
}

} // namespace elbow
