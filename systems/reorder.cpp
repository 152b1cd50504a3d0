// SPDX-License-Identifier: MIT
#include "systems/reorder.hpp"
#include <algorithm>
#include <cmath>
#include <numeric>

namespace elbow {

void reorder_particles(const DemSettings& settings, const DemClock& clock, ParticleRows rows) {
  const ParticleState& state = rows.get<ParticleState>();
  const ParticleProperties& props = rows.get<ParticleProperties>();
  const std::size_t n = state.size();
  if (settings.reorder_interval == 0 || clock.step % settings.reorder_interval != 0 || n < 2)
    return;
  // Z-order (Morton) curve over cells of one diameter: neighbours in all three directions
  // sit close in memory, so the contact loops touch few cache lines per particle.
  const double h = 2.0 * *std::max_element(props.radius.begin(), props.radius.end());
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL};
  const Vec3Array& x = state.position;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(x.x[i]) && std::isfinite(x.y[i]) && std::isfinite(x.z[i]))
      lo[0] = std::min(lo[0], x.x[i]), lo[1] = std::min(lo[1], x.y[i]),
      lo[2] = std::min(lo[2], x.z[i]);
  auto spread = [](std::uint64_t v) { // 21 bits -> every third bit
    v &= 0x1FFFFF;
    v = (v | v << 32) & 0x1F00000000FFFFULL;
    v = (v | v << 16) & 0x1F0000FF0000FFULL;
    v = (v | v << 8) & 0x100F00F00F00F00FULL;
    v = (v | v << 4) & 0x10C30C30C30C30C3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  auto cell = [&](double c, double origin) {
    const double k = std::floor((c - origin) / h);
    return std::isfinite(k) ? std::uint64_t(std::clamp(k, 0.0, double(0x1FFFFF))) : 0x1FFFFF;
  };
  std::vector<std::pair<std::uint64_t, std::uint64_t>> key(n); // (Morton code, id)
  for (std::size_t i = 0; i < n; ++i)
    key[i] = {spread(cell(x.x[i], lo[0])) << 2 | spread(cell(x.y[i], lo[1])) << 1 |
                  spread(cell(x.z[i], lo[2])),
              props.id[i]};
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return key[a] < key[b]; });
  bool identity = true;
  for (std::size_t k = 0; k < n && identity; ++k)
    identity = order[k] == k;
  if (identity) return;
  permute_particle_rows(rows, order);
}

} // namespace elbow
