// SPDX-License-Identifier: MIT
#include "systems/impact_monitor.hpp"
#include <algorithm>

namespace elbow {

void impact_monitor(const ParticleState& state, const WallContacts& wall_contacts,
                    const DemSettings& settings, const DemClock& clock, ImpactMonitor& monitor) {
  if (!monitor.enabled || state.size() == 0) return;
  const Vec3 v = state.velocity.get(0);
  const double overlap = wall_contacts.particles() > 0 ? wall_contacts.max_overlap[0] : -1e300;
  const double t = clock.time, dt = settings.dt;
  const bool touching = overlap > 0.0;
  if (touching && !monitor.in_contact) {
    Collision c;
    // Zero crossing of the signed overlap between the previous and this step.
    const double prev = monitor.last_overlap;
    const double frac = prev < 0.0 && overlap > prev ? -prev / (overlap - prev) : 0.0;
    c.t_begin = t - dt + frac * dt;
    c.speed_in = monitor.last_velocity.norm();
    monitor.collisions.push_back(c);
  }
  if (touching) {
    Collision& c = monitor.collisions.back();
    c.max_overlap = std::max(c.max_overlap, overlap);
    monitor.max_overlap = std::max(monitor.max_overlap, overlap);
  }
  if (!touching && monitor.in_contact) {
    Collision& c = monitor.collisions.back();
    const double prev = monitor.last_overlap;
    const double frac = prev > 0.0 && overlap < prev ? prev / (prev - overlap) : 1.0;
    c.t_end = t - dt + frac * dt;
    c.speed_out = v.norm();
  }
  monitor.in_contact = touching;
  monitor.last_overlap = overlap;
  if (monitor.plane_enabled) {
    const double side = (state.position.get(0) - monitor.plane_point).dot(monitor.plane_normal);
    if (monitor.last_side != 0.0 && (side > 0.0) != (monitor.last_side > 0.0))
      monitor.crossing_speeds.push_back(v.norm());
    monitor.last_side = side == 0.0 ? monitor.last_side : side;
  }
  monitor.last_velocity = v;
}

} // namespace elbow
