// SPDX-License-Identifier: MIT
#include "systems/stability_guard.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <bit>
#include <cmath>
#include <fmt/format.h>

namespace elbow {
namespace {

bool finite(const Vec3Array& a, std::size_t i) {
  return std::isfinite(a.x[i]) && std::isfinite(a.y[i]) && std::isfinite(a.z[i]);
}

TroubleEvent event(const char* kind, const ParticleState& s, const ParticleProperties& p,
                   std::size_t i, const DemClock& clock, std::string where, double value) {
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
  std::size_t non_finite = 0, runaway = 0, over = 0, crossed = 0, skipped = 0;
  double max_ratio = 0;
  void join(const Scan& o) {
    non_finite += o.non_finite;
    runaway += o.runaway;
    over += o.over;
    crossed += o.crossed;
    skipped += o.skipped;
    max_ratio = std::max(max_ratio, o.max_ratio);
  }
};

// Kinetic, rotational and gravitational energy (contact energy left out: it is >= 0, so
// this sum never exceeds the total). Serial: closed elastic scenes are small test scenes,
// and a fixed order keeps the sum identical at any thread count.
void track_energy(const ParticleState& state, const ParticleProperties& props,
                  const DemSettings& settings, const DemClock& clock, Diagnostics& diagnostics) {
  double kinetic = 0, potential = 0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    kinetic += 0.5 * props.mass[i] * state.velocity.get(i).squaredNorm() +
               0.5 * props.inertia[i] * state.angular_velocity.get(i).squaredNorm();
    potential -= props.mass[i] * settings.gravity.dot(state.position.get(i));
  }
  // Growth relative to the largest kinetic energy seen (the potential has no natural zero).
  diagnostics.energy_scale = std::max(diagnostics.energy_scale, kinetic);
  if (!diagnostics.energy_tracked) {
    diagnostics.initial_energy = kinetic + potential;
    diagnostics.energy_tracked = true;
    return;
  }
  if (diagnostics.energy_scale <= 0) return;
  const double growth =
      (kinetic + potential - diagnostics.initial_energy) / diagnostics.energy_scale;
  if (growth > diagnostics.max_energy_growth) {
    const bool first = diagnostics.max_energy_growth <= settings.energy_growth_limit;
    diagnostics.max_energy_growth = growth;
    if (first && growth > settings.energy_growth_limit && state.size() > 0)
      diagnostics.add(event("energy", state, props, 0, clock, "closed elastic scene", growth));
  }
}

// The wall part of the scan over particles [begin, end): skipped pipe queries, and the
// wall overlaps over the radius (only overlaps > 0 count). Raw pointers and branch-free
// sums, so that the loop vectorises; the largest ratio is taken as the largest bit pattern
// (the same order for doubles >= 0; a NaN ratio, which std::max would skip, is masked out).
void scan_wall_overlaps(const double* overlap, const double* radius, const std::uint8_t* flags,
                        std::size_t begin, std::size_t end, double limit, Scan& acc) {
  // crossed_wall as its own 0/1 value: GCC 12 does not vectorise "(flags & 1) != 0"
  static_assert(WallContacts::crossed_wall == 1);
  std::size_t skipped = 0, over = 0, crossed = 0;
  std::uint64_t max_bits = 0;
  for (std::size_t i = begin; i < end; ++i) {
    skipped += (flags[i] & WallContacts::pipe_query_skipped) != 0;
    const bool touching = overlap[i] > 0.0;
    const double ratio = overlap[i] / radius[i];
    const std::uint64_t keep = -std::uint64_t(touching & (ratio >= 0.0));
    max_bits = std::max(max_bits, std::bit_cast<std::uint64_t>(ratio) & keep);
    over += touching & (ratio > limit);
    crossed += std::size_t(touching) & std::size_t(flags[i] & WallContacts::crossed_wall);
  }
  acc.skipped += skipped;
  acc.over += over;
  acc.crossed += crossed;
  acc.max_ratio = std::max(acc.max_ratio, std::bit_cast<double>(max_bits));
}

// One pass over the particles (parallel, fixed-order join): non-finite states, runaway
// speeds, skipped pipe queries, and the wall overlaps of the step.
Scan scan_particles(const ParticleState& state, const ParticleProperties& props,
                    const WallContacts& wall_contacts, const DemSettings& settings) {
  const double limit = settings.overlap_warning;
  const double runaway2 = settings.runaway_speed * settings.runaway_speed;
  const std::size_t walled = wall_contacts.particles();
  return reduce_range(
      settings.parallel, state.size(), Scan{},
      [&](std::size_t begin, std::size_t end, Scan acc) {
        // Raw pointers and branch-free sums, so that the loops vectorise.
        const double *x = state.position.x.data(), *y = state.position.y.data(),
                     *z = state.position.z.data(), *vx = state.velocity.x.data(),
                     *vy = state.velocity.y.data(), *vz = state.velocity.z.data(),
                     *wx = state.angular_velocity.x.data(), *wy = state.angular_velocity.y.data(),
                     *wz = state.angular_velocity.z.data();
        std::size_t non_finite = 0, runaway = 0;
        for (std::size_t i = begin; i != end; ++i) {
          // NaN and Inf propagate through a sum: one test covers all nine values.
          non_finite +=
              !std::isfinite(x[i] + y[i] + z[i] + vx[i] + vy[i] + vz[i] + wx[i] + wy[i] + wz[i]);
          runaway += vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i] > runaway2;
        }
        acc.non_finite += non_finite;
        acc.runaway += runaway;
        const std::size_t stop = std::min(end, walled);
        if (begin < stop)
          scan_wall_overlaps(wall_contacts.max_overlap.data(), props.radius.data(),
                             wall_contacts.flags.data(), begin, stop, limit, acc);
        return acc;
      },
      [](Scan a, const Scan& b) {
        a.join(b);
        return a;
      });
}

// Rare events: find the culprit of a non-finite state or a runaway speed serially, record
// it and stop the run.
void record_fatal(const ParticleState& state, const ParticleProperties& props,
                  const DemSettings& settings, const DemClock& clock, const Scan& particles,
                  Diagnostics& diagnostics) {
  const std::size_t n = state.size();
  const double runaway2 = settings.runaway_speed * settings.runaway_speed;
  if (particles.non_finite > 0) {
    diagnostics.nan_count += particles.non_finite;
    diagnostics.fatal = true;
    for (std::size_t i = 0; i < n; ++i)
      if (!(finite(state.position, i) && finite(state.velocity, i) &&
            finite(state.angular_velocity, i))) {
        diagnostics.add(event("nan", state, props, i, clock, "", 0.0));
        diagnostics.fatal_reason =
            fmt::format("non-finite particle state (particle {}, step {}, t = {:.6g} s)",
                        props.id[i], clock.step, clock.time);
        break;
      }
  } else if (particles.runaway > 0) {
    // Blown up but still finite: stop now, before NaN reaches an output.
    diagnostics.fatal = true;
    for (std::size_t i = 0; i < n; ++i)
      if (state.velocity.get(i).squaredNorm() > runaway2) {
        const double speed = state.velocity.get(i).norm();
        diagnostics.add(event("runaway", state, props, i, clock, "", speed));
        diagnostics.fatal_reason = fmt::format(
            "particle {} reached {:.3g} m/s at step {} (t = {:.6g} s), above the runaway speed "
            "{:g} m/s (10 x the largest expected impact speed)",
            props.id[i], speed, clock.step, clock.time, settings.runaway_speed);
        break;
      }
  }
}

// The worst overlap so far, with where it happened (only when a new worst appears): on a
// wall, or between the pair of the neighbour list (rows: the particles with rows).
void record_worst_overlap(const ParticleState& state, const ParticleProperties& props,
                          const WallContacts& wall_contacts, const NeighbourList& neighbours,
                          std::size_t rows, const Walls& walls, const DemClock& clock,
                          double wall_worst, double pair_worst, Diagnostics& diagnostics) {
  const std::size_t n = state.size();
  if (wall_worst >= pair_worst) {
    for (std::size_t i = 0; i < n && i < wall_contacts.particles(); ++i)
      if (wall_contacts.max_overlap[i] / props.radius[i] == wall_worst) {
        const std::int16_t w = wall_contacts.wall[i * WallContacts::slots];
        diagnostics.worst_overlap =
            event("overlap", state, props, i, clock,
                  w >= 0 ? wall_name(walls, std::size_t(w)) : "wall", wall_worst);
        break;
      }
    return;
  }
  for (std::size_t p = 0; p < rows && diagnostics.worst_overlap.value < pair_worst; ++p)
    for (auto k = neighbours.offsets[p]; k < neighbours.offsets[p + 1]; ++k) {
      const std::uint32_t q = neighbours.partner[k];
      const double ratio = neighbours.overlap[k] / std::min(props.radius[p], props.radius[q]);
      if (ratio == pair_worst) {
        diagnostics.worst_overlap = event("overlap", state, props, p, clock,
                                          fmt::format("particle {}", props.id[q]), ratio);
        break;
      }
    }
}

// The first overlap above the limit (wall, else pair) and every wall crossing, as events.
void record_overlap_events(const ParticleState& state, const ParticleProperties& props,
                           const WallContacts& wall_contacts, const NeighbourList& neighbours,
                           std::size_t rows, const Walls& walls, const DemClock& clock,
                           double limit, const Scan& particles, const Scan& pairs,
                           Diagnostics& diagnostics) {
  const std::size_t n = state.size();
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
}

} // namespace

void stability_guard(const ParticleState& state, const ParticleProperties& props,
                     const WallContacts& wall_contacts, const NeighbourList& neighbours,
                     const Walls& walls, const DemSettings& settings, const DemClock& clock,
                     Diagnostics& diagnostics) {
  const std::size_t n = state.size();
  const double limit = settings.overlap_warning;
  const Scan particles = scan_particles(state, props, wall_contacts, settings);
  // Pairs: measured by the contact pass itself (each pair once).
  const std::size_t rows = neighbours.offsets.size() == n + 1 ? n : 0;
  Scan pairs;
  pairs.max_ratio = neighbours.max_overlap_ratio;
  pairs.over = neighbours.overlaps_over_limit;
  diagnostics.max_overlap_ratio =
      std::max({diagnostics.max_overlap_ratio, particles.max_ratio, pairs.max_ratio});
  record_fatal(state, props, settings, clock, particles, diagnostics);
  const double step_worst = std::max(particles.max_ratio, pairs.max_ratio);
  if (step_worst > limit && step_worst > diagnostics.worst_overlap.value)
    record_worst_overlap(state, props, wall_contacts, neighbours, rows, walls, clock,
                         particles.max_ratio, pairs.max_ratio, diagnostics);
  if (settings.closed_elastic) track_energy(state, props, settings, clock, diagnostics);
  record_overlap_events(state, props, wall_contacts, neighbours, rows, walls, clock, limit,
                        particles, pairs, diagnostics);
  diagnostics.overlap_warnings += particles.over + pairs.over;
  diagnostics.escapes += particles.crossed;
  diagnostics.pipe_queries_skipped += particles.skipped;
  diagnostics.particle_steps += n;
}

} // namespace elbow
