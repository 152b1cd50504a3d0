// SPDX-License-Identifier: MIT
#include "systems/reorder.hpp"
#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

namespace elbow {

void reorder_particles(const DemSettings& settings, const SimClock& clock, ParticleState& state,
                       ParticleProperties& props, WallContacts& wall_contacts, WallForces& wall,
                       ContactForces& contact, FluidForces& fluid) {
  const std::size_t n = state.size();
  if (settings.reorder_interval == 0 || clock.step % settings.reorder_interval != 0 || n < 2) return;
  const double h = 4.0 * *std::max_element(props.radius.begin(), props.radius.end());
  using Key = std::tuple<std::int64_t, std::int64_t, std::int64_t, std::uint64_t>;
  std::vector<Key> key(n);
  for (std::size_t i = 0; i < n; ++i)
    key[i] = {std::int64_t(std::floor(state.position.z[i] / h)),
              std::int64_t(std::floor(state.position.y[i] / h)),
              std::int64_t(std::floor(state.position.x[i] / h)), props.id[i]};
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return key[a] < key[b]; });
  bool identity = true;
  for (std::size_t k = 0; k < n && identity; ++k) identity = order[k] == k;
  if (identity) return;
  permute_wall_contacts(wall_contacts, order);
  permute_forces(wall, order);
  permute_forces(contact, order);
  permute_forces(fluid, order);
  permute_particles(state, props, order);
}

} // namespace elbow
