// SPDX-License-Identifier: MIT
#include "systems/wall_wear.hpp"
#include "systems/erosion.hpp"
#include <algorithm>
#include <cmath>
#include <numbers>

namespace elbow {

void wall_wear(const ParticleState& state, const ParticleProperties& props, const Walls& walls,
               const WallContacts& contacts, const PipeWallCells& cells,
               const WearSettings& settings, const DemClock& clock, WallWear& wear) {
  if (!walls.pipe || clock.time < settings.start) return;
  const PipeSystem& pipe = *walls.pipe;
  const std::size_t n = std::min(state.size(), contacts.particles());
  constexpr double bin_width = 0.5 * std::numbers::pi / WallWear::angle_bins;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(contacts.flags[i] & WallContacts::pipe_impact)) continue;
    const PipeWallPoint w = pipe_wall_query(pipe, state.position.get(i));
    const Vec3 v = state.velocity.get(i);
    const double approach = -v.dot(w.normal); // the normal points from the wall into the pipe
    if (!(approach > 0.0)) {
      ++wear.grazing;
      continue;
    }
    const std::ptrdiff_t cell = wall_cell_of(pipe, cells, w);
    if (cell < 0) {
      ++wear.unplaced;
      continue;
    }
    const std::size_t c = std::size_t(cell);
    const double along = (v + approach * w.normal).norm();
    const double alpha = std::atan2(approach, along);
    const double speed = v.norm(), mass = props.mass[i];
    ++wear.total_impacts;
    ++wear.impacts[c];
    wear.normal_speed_sum[c] += approach;
    wear.tangential_speed_sum[c] += along;
    const int bin = std::min(WallWear::angle_bins - 1, int(alpha / bin_width));
    ++wear.angle_count[c * WallWear::angle_bins + std::size_t(bin)];
    wear.energy[c] += 0.5 * mass * speed * speed;
    wear.finnie_volume[c] += erosion::finnie_volume(mass, speed, alpha, settings.flow_stress);
    wear.oka_volume[c] +=
        erosion::oka_volume(mass, 2.0 * props.radius[i], speed, alpha, settings.vickers_hardness,
                            settings.oka_wear_constant);
  }
}

} // namespace elbow
