// SPDX-License-Identifier: MIT
// Run-wide constants and the clock, as components so systems declare that they read them.
#pragma once
#include "components/fields.hpp"
#include "components/vec3.hpp"
#include <atomic>
#include <cstdint>

namespace elbow {

class WorkTeam; // systems/work_team.hpp

// How particle loops run (systems/parallel.hpp); results do not depend on it. The counters
// are evidence for tests and the summary that the parallel path ran: loops that took it, and
// chunks of them run on a thread other than the caller's (integer counts commute, so they
// are the same whatever the order of the increments).
// Defaults of the particle-loop policy (measured, bench/README.md).
inline constexpr std::size_t default_serial_below = 8192;
inline constexpr std::size_t default_particle_grain = 1024;

struct ParallelPolicy {
  std::size_t serial_below = default_serial_below; // smaller loops run serially (dem.serial_below)
  std::size_t grain = default_particle_grain;      // particles per task (dem.parallel_grain)
  mutable std::atomic<std::uint64_t> parallel_loops{0}, helper_chunks{0};
  // The DEM sub-steps' spinning team (set by the engine for coupled runs), null: oneTBB.
  WorkTeam* team = nullptr;
  ParallelPolicy() = default;
  ParallelPolicy(const ParallelPolicy& o) { *this = o; }
  ParallelPolicy& operator=(const ParallelPolicy& o) {
    serial_below = o.serial_below;
    grain = o.grain;
    team = o.team;
    parallel_loops.store(o.parallel_loops.load());
    helper_chunks.store(o.helper_chunks.load());
    return *this;
  }
};

struct DemSettings {
  double dt = 5e-6;                   // s
  Vec3 gravity{0, 0, -9.81};          // m/s^2
  double overlap_warning = 0.2;       // overlap / smaller radius counted as excessive
  double skin_ratio = 1.0;            // largest neighbour-list skin / largest radius
  std::uint64_t skin_steps = 40;      // steps at its speed that a particle's allowance covers
  std::uint64_t reorder_interval = 0; // steps between reorderings by cell (0 = never)
  // A particle faster than this has blown up: the guard stops the run before NaN appears.
  // 10 x the largest expected impact speed, at least 100 m/s (set by the scene).
  double runaway_speed = 1e3; // m/s
  // No inlet, no open pipe, no gas and restitution 1 everywhere: energy must not grow.
  bool closed_elastic = false;
  double energy_growth_limit = 0.01; // relative growth that the guard reports
  ParallelPolicy parallel;
  static constexpr std::string_view component_name = "DemSettings";
  static constexpr Persistence persistence = Persistence::scene;
};

// The DEM's clock: written by the DEM sub-steps (engine/run/simulation.cpp, advance), read by
// the DEM systems. The gas has a clock of its own, so that the gas step may run beside the
// DEM sub-steps (docs/design.md, "The schedule").
struct DemClock {
  std::uint64_t step = 0; // DEM steps done
  double time = 0;        // s, time at the end of the step being computed
  static constexpr std::string_view component_name = "DemClock";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("step", &DemClock::step), field("time", &DemClock::time)};
  }
};

// The gas's clock: set before each gas step (its count and the time at its end), read by
// the gas stage and by the coupling's freeze of the gas field.
struct GasClock {
  std::uint64_t step = 0; // gas steps done
  double time = 0;        // s
  static constexpr std::string_view component_name = "GasClock";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("step", &GasClock::step), field("time", &GasClock::time)};
  }
};

} // namespace elbow
