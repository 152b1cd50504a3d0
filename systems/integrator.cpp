// SPDX-License-Identifier: MIT
#include "systems/integrator.hpp"
#include "systems/parallel.hpp"
#include <algorithm>

namespace elbow {
namespace {

// Raw views of the force buffers; a buffer shorter than the particle count lacks the
// newest particles (inserted after the last force pass), which have no force yet.
// columns: 6, or 3 for a buffer whose torque is zero by construction (the gas exerts none:
// FluidForces), which is not read (adding +0.0 to the sum, which starts at +0.0, changes no bit).
struct ForceView {
  const double *fx, *fy, *fz, *tx, *ty, *tz;
  std::size_t n;
  int columns;
  ForceView(const ForceBuffer& b, bool torque)
      : fx(b.force.x.data()), fy(b.force.y.data()), fz(b.force.z.data()), tx(b.torque.x.data()),
        ty(b.torque.y.data()), tz(b.torque.z.data()), n(b.force.size()), columns(torque ? 6 : 3) {}
};

constexpr std::size_t kick_block_size = 256;

// The kick of one block (plain restrict pointers, so that the loop vectorises).
void kick_block(std::size_t count, const double (*f)[kick_block_size], double h, double gx,
                double gy, double gz, const double* __restrict mass,
                const double* __restrict inertia, double* __restrict vx, double* __restrict vy,
                double* __restrict vz, double* __restrict wx, double* __restrict wy,
                double* __restrict wz) {
  for (std::size_t k = 0; k < count; ++k) {
    const double hm = h / mass[k], hi = h / inertia[k];
    vx[k] += hm * f[0][k] + h * gx;
    vy[k] += hm * f[1][k] + h * gy;
    vz[k] += hm * f[2][k] + h * gz;
    wx[k] += hi * f[3][k];
    wy[k] += hi * f[4][k];
    wz[k] += hi * f[5][k];
  }
}

void drift_block(std::size_t count, double dt, const double* __restrict vx,
                 const double* __restrict vy, const double* __restrict vz, double* __restrict x,
                 double* __restrict y, double* __restrict z) {
  for (std::size_t k = 0; k < count; ++k) {
    x[k] += dt * vx[k];
    y[k] += dt * vy[k];
    z[k] += dt * vz[k];
  }
}

// v += dt/2 (F/m + g), w += dt/2 T/I, summing the sources in a fixed order (wall, contact,
// fluid); then, if `drift`, x += dt v.
void kick(const ParticleProperties& props, const WallForces& wall, const ContactForces& contact,
          const FluidForces& fluid, const DemSettings& settings, ParticleState& state, bool drift) {
  const double h = 0.5 * settings.dt, dt = settings.dt;
  const double gx = settings.gravity.x(), gy = settings.gravity.y(), gz = settings.gravity.z();
  const ForceView sources[3] = {ForceView(wall, true), ForceView(contact, true),
                                ForceView(fluid, false)};
  double* __restrict vx = state.velocity.x.data();
  double* __restrict vy = state.velocity.y.data();
  double* __restrict vz = state.velocity.z.data();
  double* __restrict wx = state.angular_velocity.x.data();
  double* __restrict wy = state.angular_velocity.y.data();
  double* __restrict wz = state.angular_velocity.z.data();
  double* __restrict x = state.position.x.data();
  double* __restrict y = state.position.y.data();
  double* __restrict z = state.position.z.data();
  const double *mass = props.mass.data(), *inertia = props.inertia.data();
  for_each_range(settings.parallel, state.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t b = begin; b < end; b += kick_block_size) {
      const std::size_t e = std::min(end, b + kick_block_size);
      double f[6][kick_block_size] = {}; // force and torque sums of this block
      for (const ForceView& s : sources) {
        const double* src[6] = {s.fx, s.fy, s.fz, s.tx, s.ty, s.tz};
        const std::size_t stop = std::min(e, s.n);
        for (int c = 0; c < s.columns; ++c)
          for (std::size_t i = b; i < stop; ++i)
            f[c][i - b] += src[c][i];
      }
      kick_block(e - b, f, h, gx, gy, gz, mass + b, inertia + b, vx + b, vy + b, vz + b, wx + b,
                 wy + b, wz + b);
      if (drift) drift_block(e - b, dt, vx + b, vy + b, vz + b, x + b, y + b, z + b);
    }
  });
}

} // namespace

void integrate_kick_drift(const ParticleProperties& props, const WallForces& wall,
                          const ContactForces& contact, const FluidForces& fluid,
                          const DemSettings& settings, ParticleState& state) {
  kick(props, wall, contact, fluid, settings, state, true);
}

void integrate_kick(const ParticleProperties& props, const WallForces& wall,
                    const ContactForces& contact, const FluidForces& fluid,
                    const DemSettings& settings, ParticleState& state) {
  kick(props, wall, contact, fluid, settings, state, false);
}

} // namespace elbow
