// SPDX-License-Identifier: MIT
// Numerical-trouble records: every event carries what is needed to diagnose it.
#pragma once
#include "components/fields.hpp"
#include "components/vec3.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace elbow {

struct TroubleEvent {
  std::string kind; // "nan", "runaway", "overlap", "escape", "energy"
  std::uint64_t particle_id = 0;
  std::uint64_t step = 0;
  double time = 0;
  Vec3 position{0, 0, 0}, velocity{0, 0, 0};
  std::string where; // e.g. wall name
  double value = 0;  // overlap ratio, ...
  static constexpr auto fields() {
    return std::tuple{field("kind", &TroubleEvent::kind),
                      field("particle_id", &TroubleEvent::particle_id),
                      field("step", &TroubleEvent::step),
                      field("time", &TroubleEvent::time),
                      field("position", &TroubleEvent::position),
                      field("velocity", &TroubleEvent::velocity),
                      field("where", &TroubleEvent::where),
                      field("value", &TroubleEvent::value)};
  }
};

struct Diagnostics {
  // The worst overlap above dem.overlap_warning so far (value = overlap / smaller radius;
  // where = wall name or "particle ID"); kind is empty until there is one.
  TroubleEvent worst_overlap;
  // Closed elastic scenes (DemSettings::closed_elastic): kinetic + rotational + potential
  // energy at the first step, and its largest growth since, relative to the largest kinetic
  // energy seen.
  bool energy_tracked = false;
  double initial_energy = 0, energy_scale = 0; // J
  double max_energy_growth = 0;
  std::string fatal_reason; // why the guard stopped the run
  std::uint64_t nan_count = 0;
  std::uint64_t overlap_warnings = 0;     // contact-steps with overlap above the threshold
  std::uint64_t escapes = 0;              // particle centres that crossed a wall surface
  double max_overlap_ratio = 0;           // max over all contacts of overlap / radius
  std::uint64_t particle_steps = 0;       // particles x steps checked
  std::uint64_t pipe_queries_skipped = 0; // particle-steps without a pipe query (clearance)
  std::vector<TroubleEvent> events;       // first events of each kind (capped)
  static constexpr std::size_t max_events_per_kind = 20;
  bool fatal = false; // NaN/Inf or a runaway speed: the run stops
  void add(const TroubleEvent& e);
  static constexpr std::string_view component_name = "Diagnostics";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("nan_count", &Diagnostics::nan_count),
                      field("overlap_warnings", &Diagnostics::overlap_warnings),
                      field("escapes", &Diagnostics::escapes),
                      field("max_overlap_ratio", &Diagnostics::max_overlap_ratio),
                      field("particle_steps", &Diagnostics::particle_steps),
                      field("pipe_queries_skipped", &Diagnostics::pipe_queries_skipped),
                      field("fatal", &Diagnostics::fatal),
                      field("events", &Diagnostics::events),
                      field("worst_overlap", &Diagnostics::worst_overlap),
                      field("max_energy_growth", &Diagnostics::max_energy_growth)};
  }
};

// Collisions of particle 0 with any wall (single-particle studies).
struct Collision {
  double t_begin = 0, t_end = 0;
  double speed_in = 0, speed_out = 0; // normal speed before and after, m/s
  double max_overlap = 0;             // m
  static constexpr auto fields() {
    return std::tuple{field("t_begin", &Collision::t_begin), field("t_end", &Collision::t_end),
                      field("speed_in", &Collision::speed_in),
                      field("speed_out", &Collision::speed_out),
                      field("max_overlap", &Collision::max_overlap)};
  }
};

struct ImpactMonitor {
  bool enabled = false;
  bool in_contact = false;
  std::vector<Collision> collisions;
  double max_overlap = 0; // m, over the run
  bool plane_enabled = false;
  Vec3 plane_point{0, 0, 0}, plane_normal{0, 0, 1};
  double last_side = 0;
  std::vector<double> crossing_speeds; // |v| of particle 0 at each plane crossing
  Vec3 last_velocity{0, 0, 0};
  double last_overlap = -1e300;
  double initial_speed = 0; // |v| of particle 0 at t = 0
  static constexpr std::string_view component_name = "ImpactMonitor";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("in_contact", &ImpactMonitor::in_contact),
                      field("max_overlap", &ImpactMonitor::max_overlap),
                      field("last_side", &ImpactMonitor::last_side),
                      field("crossing_speeds", &ImpactMonitor::crossing_speeds),
                      field("last_velocity", &ImpactMonitor::last_velocity),
                      field("last_overlap", &ImpactMonitor::last_overlap),
                      field("initial_speed", &ImpactMonitor::initial_speed),
                      field("collisions", &ImpactMonitor::collisions)};
  }
};

} // namespace elbow
