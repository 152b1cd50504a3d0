// SPDX-License-Identifier: MIT
#include "systems/integrator.hpp"
#include "systems/parallel.hpp"
#include <algorithm>

namespace elbow {
namespace {

// Raw views of the force buffers; a buffer shorter than the particle count lacks the
// newest particles (inserted after the last force pass), which have no force yet.
struct ForceView {
  const double *fx, *fy, *fz, *tx, *ty, *tz;
  std::size_t n;
  explicit ForceView(const ForceBuffer& b)
      : fx(b.force.x.data()), fy(b.force.y.data()), fz(b.force.z.data()), tx(b.torque.x.data()),
        ty(b.torque.y.data()), tz(b.torque.z.data()), n(b.force.size()) {}
};

// v += dt/2 (F/m + g), w += dt/2 T/I, summing the sources in a fixed order (wall, contact,
// fluid); then, if `drift`, x += dt v.
void kick(const ParticleProperties& props, const WallForces& wall, const ContactForces& contact,
          const FluidForces& fluid, const DemSettings& settings, ParticleState& state,
          bool drift) {
  const double h = 0.5 * settings.dt, dt = settings.dt;
  const double gx = settings.gravity.x(), gy = settings.gravity.y(), gz = settings.gravity.z();
  const ForceView sources[3] = {ForceView(wall), ForceView(contact), ForceView(fluid)};
  double *vx = state.velocity.x.data(), *vy = state.velocity.y.data(), *vz = state.velocity.z.data();
  double *wx = state.angular_velocity.x.data(), *wy = state.angular_velocity.y.data(),
         *wz = state.angular_velocity.z.data();
  double *x = state.position.x.data(), *y = state.position.y.data(), *z = state.position.z.data();
  const double *mass = props.mass.data(), *inertia = props.inertia.data();
  for_each_slot(state.size(), [&](std::size_t i) {
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    for (const ForceView& s : sources)
      if (i < s.n) {
        fx += s.fx[i], fy += s.fy[i], fz += s.fz[i];
        tx += s.tx[i], ty += s.ty[i], tz += s.tz[i];
      }
    const double hm = h / mass[i], hi = h / inertia[i];
    vx[i] += hm * fx + h * gx;
    vy[i] += hm * fy + h * gy;
    vz[i] += hm * fz + h * gz;
    wx[i] += hi * tx;
    wy[i] += hi * ty;
    wz[i] += hi * tz;
    if (drift) {
      x[i] += dt * vx[i];
      y[i] += dt * vy[i];
      z[i] += dt * vz[i];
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
