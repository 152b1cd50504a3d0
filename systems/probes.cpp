// SPDX-License-Identifier: MIT
#include "systems/probes.hpp"
#include <algorithm>
#include <cmath>

namespace elbow {

void probe_sample(const ParticleState& state, const ParticleProperties& props,
                  const DemSettings& settings, const SimClock& clock, ProbeSet& probes) {
  const double dt = settings.dt;
  const double half_d = 0.5 * probes.diameter;
  for (Probe& probe : probes.probes) {
    if (clock.time <= probe.t_start || clock.time > probe.t_end) continue;
    for (std::size_t i = 0; i < state.size(); ++i) {
      const Vec3 x = state.position.get(i);
      const Vec3 v = state.velocity.get(i);
      const double now = (x - probe.point).dot(probe.axis);
      const double before = now - dt * v.dot(probe.axis);
      if (!(before < 0.0 && now >= 0.0)) continue;
      const Vec3 d = x - probe.point;
      const double u = d.dot(probe.radial), w = d.dot(probe.binormal);
      if (u * u + w * w > half_d * half_d * 1.0001) continue;
      const double xi = std::clamp(u / probes.diameter + 0.5, 0.0, 1.0 - 1e-12);
      const int b = int(xi * probe.bins);
      const double m = props.mass[i];
      probe.mass[b] += m;
      probe.speed_mass[b] += m * v.norm();
      probe.axial_mass[b] += m * v.dot(probe.axis);
      ++probe.crossings;
      if (probe.map_bins > 0) {
        const double eta = std::clamp(w / probes.diameter + 0.5, 0.0, 1.0 - 1e-12);
        probe.map_mass[std::size_t(xi * probe.map_bins) * std::size_t(probe.map_bins) +
                       std::size_t(eta * probe.map_bins)] += m;
      }
    }
  }
}

} // namespace elbow
