// SPDX-License-Identifier: MIT
#include "systems/line_holdup.hpp"
#include <algorithm>

namespace elbow {

void line_holdup(const Walls& walls, const FluidGrid& grid, const GasMomentumSource& source,
                 const GasClock& gas_clock, const DemClock& clock, const ParticleState& state,
                 const WallContacts& contacts, const ParticleCounts& counts, LineHoldup& holdup) {
  if (!walls.pipe || holdup.segments == 0 || gas_clock.step % std::uint64_t(holdup.every) != 0)
    return;
  const PipeSystem& pipe = *walls.pipe;
  const std::size_t first = holdup.held.size();
  holdup.held.resize(first + holdup.segments, 0.0);
  holdup.settled.resize(first + holdup.segments, 0.0);
  const std::int16_t pipe_wall = std::int16_t(walls.planes.size());
  const std::size_t n = std::min(state.size(), contacts.particles());
  const double slow2 = holdup.settled_speed * holdup.settled_speed;
  for (std::size_t i = 0; i < n; ++i) {
    const PipeWallPoint w = pipe_wall_query(pipe, state.position.get(i));
    if (w.segment < 0) continue;
    const std::size_t k = first + std::size_t(w.segment);
    holdup.held[k] += 1.0;
    bool on_wall = false;
    for (std::size_t s = 0; s < WallContacts::slots; ++s)
      on_wall = on_wall || contacts.wall[i * WallContacts::slots + s] == pipe_wall;
    if (on_wall && state.velocity.get(i).squaredNorm() < slow2) holdup.settled[k] += 1.0;
  }
  holdup.solids_force.resize(first + holdup.segments, 0.0);
  if (source.S.size() >= grid.n_fluid && holdup.cell_piece.size() == grid.n_fluid) {
    const double h3 = grid.h * grid.h * grid.h;
    for (std::size_t c = 0; c < grid.n_fluid; ++c) { // cell order: deterministic sums
      const std::size_t k = std::size_t(holdup.cell_piece[c]);
      holdup.solids_force[first + k] +=
          grid.volume_fraction[c] * h3 * source.S.get(c).dot(holdup.cell_direction[c]);
    }
  }
  holdup.time.push_back(clock.time);
  holdup.inserted.push_back(double(counts.inserted));
  holdup.removed_outlet.push_back(double(counts.removed_outlet));
}

} // namespace elbow
