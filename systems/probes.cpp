// SPDX-License-Identifier: MIT
#include "systems/probes.hpp"
#include "systems/coupling/interpolation.hpp"
#include "systems/flag_scan.hpp"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace elbow {

namespace {
struct Crossing {
  std::uint64_t id;
  std::size_t slot;
  double xi, eta; // across the pipe: radial (inner 0 -> outer 1) and binormal, in [0, 1)
};
} // namespace

void probe_sample(const ParticleState& state, const ParticleProperties& props,
                  const DemSettings& settings, const DemClock& clock, ProbeSet& probes) {
  const double dt = settings.dt;
  const double half_d = 0.5 * probes.diameter;
  std::vector<Crossing> crossings, back;
  std::vector<unsigned char> candidate;
  for (Probe& probe : probes.probes) {
    if (clock.time <= probe.t_start || clock.time > probe.t_end) continue;
    crossings.clear();
    back.clear();
    // A branch-free screen over all particles (signed distances to the probe plane now and
    // a step ago, with a margin far above rounding), then the exact test for candidates.
    const std::size_t n = state.size();
    candidate.resize(n);
    {
      const double *x = state.position.x.data(), *y = state.position.y.data(),
                   *z = state.position.z.data(), *vx = state.velocity.x.data(),
                   *vy = state.velocity.y.data(), *vz = state.velocity.z.data();
      const double ax = probe.axis.x(), ay = probe.axis.y(), az = probe.axis.z();
      const double offset = probe.point.dot(probe.axis), margin = 1e-9;
      unsigned char* flag = candidate.data();
      for (std::size_t i = 0; i < n; ++i) {
        const double now = x[i] * ax + y[i] * ay + z[i] * az - offset;
        const double moved = dt * (vx[i] * ax + vy[i] * ay + vz[i] * az);
        const double before = now - moved;
        // either way through the plane: downstream (binned) or upstream (the backflow)
        flag[i] = ((now >= -margin) & (before < margin)) | ((now < margin) & (before >= -margin));
      }
    }
    for_each_flagged(candidate.data(), 0, n, [&](std::size_t i) {
      // Runs right after the drift: x = x_before + dt v exactly, v the drift velocity.
      const Vec3 x = state.position.get(i);
      const Vec3 v = state.velocity.get(i);
      const double now = (x - probe.point).dot(probe.axis);
      const double before = now - dt * v.dot(probe.axis);
      const bool downstream = before < 0.0 && now >= 0.0;
      const bool upstream = before >= 0.0 && now < 0.0;
      if (!downstream && !upstream) return;
      const Vec3 d = x - probe.point;
      const double u = d.dot(probe.radial), w = d.dot(probe.binormal);
      if (u * u + w * w > half_d * half_d * 1.0001) return;
      if (upstream) {
        back.push_back({props.id[i], i, 0.0, 0.0});
        return;
      }
      crossings.push_back({props.id[i], i, std::clamp(u / probes.diameter + 0.5, 0.0, 1.0 - 1e-12),
                           std::clamp(w / probes.diameter + 0.5, 0.0, 1.0 - 1e-12)});
    });
    // Accumulate in id order: the sums do not depend on storage order.
    const auto by_id = [](const Crossing& a, const Crossing& b) { return a.id < b.id; };
    std::sort(crossings.begin(), crossings.end(), by_id);
    std::sort(back.begin(), back.end(), by_id);
    for (const Crossing& c : back) {
      probe.back_mass += props.mass[c.slot];
      ++probe.back_crossings;
    }
    for (const Crossing& c : crossings) {
      const Vec3 v = state.velocity.get(c.slot);
      const std::size_t b = std::size_t(c.xi * probe.bins);
      const double m = props.mass[c.slot];
      probe.mass[b] += m;
      probe.speed_mass[b] += m * v.norm();
      probe.axial_mass[b] += m * v.dot(probe.axis);
      ++probe.crossings;
      if (!probe.class_mass.empty()) {
        const std::size_t k =
            class_of(probes.sizes, 2.0 * props.radius[c.slot]) * std::size_t(probe.bins) + b;
        probe.class_mass[k] += m;
        probe.class_axial_mass[k] += m * v.dot(probe.axis);
      }
      if (probe.map_bins > 0)
        probe.map_mass[std::size_t(c.xi * probe.map_bins) * std::size_t(probe.map_bins) +
                       std::size_t(c.eta * probe.map_bins)] += m;
    }
  }
}

void probe_gas_profile(const FluidGrid& grid, const Walls& walls, const CouplingSettings& coupling,
                       const DemClock& clock, const FrozenGasField& field, ProbeSet& probes) {
  if (!walls.pipe) return;
  const double nu = coupling.gas.viscosity / coupling.gas.density;
  for (Probe& probe : probes.probes) {
    if (clock.time <= probe.t_start || clock.time > probe.t_end) continue;
    InterpolationReport counts;
    for (int b = 0; b < probe.bins; ++b) {
      const double xi = (b + 0.5) / probe.bins;
      const Vec3 x = probe.point + (xi - 0.5) * probes.diameter * probe.radial;
      const GasAtPoint at = gas_state_at(grid, *walls.pipe, field.u, field.grad_p, nu, x, counts);
      probe.gas_axial_sum[std::size_t(b)] += at.velocity.dot(probe.axis);
    }
    probe.gas_samples += 1.0;
  }
}

void probe_watch(const ParticleState& state, const ParticleCounts& counts, const DemClock& clock,
                 ProbeSet& probes) {
  ProbeWatch& w = probes.watch;
  if (!probes.watching || w.opened_at >= 0) return;
  if (!w.time.empty() && clock.time < w.time.back() + w.every - 1e-12) return;
  w.time.push_back(clock.time);
  w.particles.push_back(double(state.size()));
  w.inserted.push_back(double(counts.inserted));
  w.removed_outlet.push_back(double(counts.removed_outlet));
  if (clock.time - w.span < w.inlet_start - 1e-12) return; // the inlet ran less than a span
  const std::size_t now = w.time.size() - 1;
  std::size_t then = now;
  while (then > 0 && w.time[then - 1] >= clock.time - w.span - 1e-12)
    --then;
  if (then == now) return;
  const double in = w.inserted[now] - w.inserted[then];
  const double out = w.removed_outlet[now] - w.removed_outlet[then];
  const double change = std::abs(w.particles[now] - w.particles[then]);
  if (!(in > 0) || std::abs(out / in - 1.0) > w.tolerance ||
      change > w.tolerance * w.particles[now])
    return;
  w.opened_at = clock.time;
  for (Probe& probe : probes.probes)
    if (probe.auto_start) probe.t_start = clock.time;
}

} // namespace elbow
