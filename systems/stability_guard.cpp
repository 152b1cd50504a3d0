// SPDX-License-Identifier: MIT
#include "systems/stability_guard.hpp"
#include <cmath>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

namespace elbow {
namespace {

bool finite(const Vec3Array& a, std::size_t i) {
  return std::isfinite(a.x[i]) && std::isfinite(a.y[i]) && std::isfinite(a.z[i]);
}

TroubleEvent event(const char* kind, const ParticleState& s, const ParticleProperties& p,
                   std::size_t i, const SimClock& clock, std::string where, double value) {
  return {kind, p.id[i], clock.step, clock.time, s.position.get(i), s.velocity.get(i),
          std::move(where), value};
}

std::string wall_name(const Walls& walls, std::size_t w) {
  if (w >= walls.planes.size()) return "pipe";
  return walls.planes[w].name.empty() ? fmt::format("wall[{}]", w) : walls.planes[w].name;
}

} // namespace

void stability_guard(const ParticleState& state, const ParticleProperties& props,
                     const WallContacts& wall_contacts, const PairContacts& pair_contacts,
                     const Walls& walls, const DemSettings& settings, const SimClock& clock,
                     Diagnostics& diagnostics) {
  const std::size_t n = state.size();
  // Integer counts and a max: the reduction result does not depend on the split.
  const std::size_t bad = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, 4096), std::size_t(0),
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
          acc += !(finite(state.position, i) && finite(state.velocity, i) &&
                   finite(state.angular_velocity, i));
        return acc;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
  if (bad > 0) {
    diagnostics.nan_count += bad;
    diagnostics.fatal = true;
    for (std::size_t i = 0; i < n; ++i)
      if (!(finite(state.position, i) && finite(state.velocity, i))) {
        diagnostics.add(event("nan", state, props, i, clock, "", 0.0));
        break;
      }
  }
  const std::size_t nw = wall_contacts.wall_count;
  for (std::size_t i = 0; i < n && nw > 0; ++i)
    for (std::size_t w = 0; w < nw; ++w) {
      const std::size_t c = wall_contacts.index(i, w);
      const double ratio = wall_contacts.overlap[c] / props.radius[i];
      if (ratio > diagnostics.max_overlap_ratio) diagnostics.max_overlap_ratio = ratio;
      if (ratio > settings.overlap_warning) {
        if (diagnostics.overlap_warnings++ == 0)
          diagnostics.add(event("overlap", state, props, i, clock, wall_name(walls, w), ratio));
      }
      if (wall_contacts.crossed[c]) {
        ++diagnostics.escapes;
        diagnostics.add(event("escape", state, props, i, clock, wall_name(walls, w), ratio));
      }
    }
  for (std::size_t c = 0; c < pair_contacts.size(); ++c) {
    const auto a = pair_contacts.i[c], b = pair_contacts.j[c];
    const double ratio = pair_contacts.overlap[c] / std::min(props.radius[a], props.radius[b]);
    if (ratio > diagnostics.max_overlap_ratio) diagnostics.max_overlap_ratio = ratio;
    if (ratio > settings.overlap_warning && diagnostics.overlap_warnings++ == 0)
      diagnostics.add(event("overlap", state, props, a, clock,
                            fmt::format("particle {}", props.id[b]), ratio));
  }
}

} // namespace elbow
