// SPDX-License-Identifier: MIT
#include "systems/stability_guard.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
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
  return {
      kind, p.id[i], clock.step, clock.time, s.position.get(i), s.velocity.get(i), std::move(where),
      value};
}

std::string wall_name(const Walls& walls, std::size_t w) {
  if (w >= walls.planes.size()) return "pipe";
  return walls.planes[w].name.empty() ? fmt::format("wall[{}]", w) : walls.planes[w].name;
}

// Counts and a max: the reduction gives the same result for any split (deterministic).
struct Scan {
  std::size_t non_finite = 0, over = 0, crossed = 0, skipped = 0;
  double max_ratio = 0;
  void join(const Scan& o) {
    non_finite += o.non_finite;
    over += o.over;
    crossed += o.crossed;
    skipped += o.skipped;
    max_ratio = std::max(max_ratio, o.max_ratio);
  }
};

} // namespace

void stability_guard(const ParticleState& state, const ParticleProperties& props,
                     const WallContacts& wall_contacts, const NeighbourList& neighbours,
                     const Walls& walls, const DemSettings& settings, const SimClock& clock,
                     Diagnostics& diagnostics) {
  const std::size_t n = state.size();
  const double limit = settings.overlap_warning;
  const Scan particles = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, reduce_grain(settings.parallel, n)), Scan{},
      [&](const tbb::blocked_range<std::size_t>& r, Scan acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          // NaN and Inf propagate through a sum: one test covers all nine values.
          acc.non_finite +=
              !std::isfinite(state.position.x[i] + state.position.y[i] + state.position.z[i] +
                             state.velocity.x[i] + state.velocity.y[i] + state.velocity.z[i] +
                             state.angular_velocity.x[i] + state.angular_velocity.y[i] +
                             state.angular_velocity.z[i]);
          if (i < wall_contacts.particles())
            acc.skipped += (wall_contacts.flags[i] & WallContacts::pipe_query_skipped) != 0;
          if (i < wall_contacts.particles() && wall_contacts.max_overlap[i] > 0.0) {
            const double ratio = wall_contacts.max_overlap[i] / props.radius[i];
            acc.max_ratio = std::max(acc.max_ratio, ratio);
            acc.over += ratio > limit;
            acc.crossed += (wall_contacts.flags[i] & WallContacts::crossed_wall) != 0;
          }
        }
        return acc;
      },
      [](Scan a, const Scan& b) {
        a.join(b);
        return a;
      });
  // Pairs: measured by the contact pass itself (each pair once).
  const std::size_t rows = neighbours.offsets.size() == n + 1 ? n : 0;
  Scan pairs;
  pairs.max_ratio = neighbours.max_overlap_ratio;
  pairs.over = neighbours.overlaps_over_limit;
  diagnostics.max_overlap_ratio =
      std::max({diagnostics.max_overlap_ratio, particles.max_ratio, pairs.max_ratio});

  // Rare events: find the culprits serially and record them.
  if (particles.non_finite > 0) {
    diagnostics.nan_count += particles.non_finite;
    diagnostics.fatal = true;
    for (std::size_t i = 0; i < n; ++i)
      if (!(finite(state.position, i) && finite(state.velocity, i))) {
        diagnostics.add(event("nan", state, props, i, clock, "", 0.0));
        break;
      }
  }
  if (particles.over + particles.crossed > 0) {
    bool first_overlap = diagnostics.overlap_warnings == 0;
    for (std::size_t i = 0; i < n && i < wall_contacts.particles(); ++i) {
      const double ratio = wall_contacts.max_overlap[i] / props.radius[i];
      const std::int16_t w = wall_contacts.wall[i * WallContacts::slots];
      const std::string where = w >= 0 ? wall_name(walls, std::size_t(w)) : "wall";
      if (ratio > limit && first_overlap) {
        diagnostics.add(event("overlap", state, props, i, clock, where, ratio));
        first_overlap = false;
      }
      if (wall_contacts.flags[i] & WallContacts::crossed_wall)
        diagnostics.add(event("escape", state, props, i, clock, where, ratio));
    }
  }
  if (pairs.over > 0 && diagnostics.overlap_warnings == 0 && particles.over == 0)
    for (std::size_t p = 0; p < rows; ++p) {
      bool found = false;
      for (auto k = neighbours.offsets[p]; k < neighbours.offsets[p + 1] && !found; ++k) {
        const std::uint32_t q = neighbours.partner[k];
        const double ratio = neighbours.overlap[k] / std::min(props.radius[p], props.radius[q]);
        if (q > p && ratio > limit) {
          diagnostics.add(event("overlap", state, props, p, clock,
                                fmt::format("particle {}", props.id[q]), ratio));
          found = true;
        }
      }
      if (found) break;
    }
  diagnostics.overlap_warnings += particles.over + pairs.over;
  diagnostics.escapes += particles.crossed;
  diagnostics.pipe_queries_skipped += particles.skipped;
  diagnostics.particle_steps += n;
}

} // namespace elbow
