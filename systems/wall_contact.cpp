// SPDX-License-Identifier: MIT
#include "systems/wall_contact.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/parallel.hpp"

namespace elbow {

double wall_side_distance(const Walls& walls, std::size_t w, const Vec3& p, Vec3& normal) {
  if (w < walls.planes.size()) {
    const Plane& plane = walls.planes[w];
    normal = plane.normal;
    return (p - plane.point).dot(plane.normal);
  }
  const PipeWallPoint q = pipe_wall_query(*walls.pipe, p);
  normal = q.normal;
  return -q.signed_distance;
}

void wall_contact(const ParticleState& state, const ParticleProperties& props, const Walls& walls,
                  const MaterialTable& materials, const DemSettings& settings,
                  WallContacts& contacts, WallForces& forces) {
  const std::size_t n = state.size();
  const std::size_t nw = walls.count();
  contacts.wall_count = nw;
  contacts.resize(n);
  forces.reset(n);
  const double dt = settings.dt;
  for_each_slot(n, [&](std::size_t i) {
    const Vec3 x = state.position.get(i);
    const double radius = props.radius[i];
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    for (std::size_t w = 0; w < nw; ++w) {
      const std::size_t c = contacts.index(i, w);
      Vec3 wall_normal;
      const double d = wall_side_distance(walls, w, x, wall_normal);
      const double side = d >= 0.0 ? 1.0 : -1.0;
      contacts.crossed[c] = contacts.side[c] != 0.0 && contacts.side[c] != side;
      contacts.side[c] = side;
      const double overlap = radius - std::abs(d);
      contacts.overlap[c] = overlap;
      if (overlap <= 0.0) {
        contacts.tangential.set(c, Vec3::Zero());
        contacts.normal_force[c] = 0.0;
        continue;
      }
      const Vec3 normal = side * wall_normal; // from the wall towards the centre
      const Vec3 lever = -(radius - overlap) * normal;
      const Vec3 omega = state.angular_velocity.get(i);
      const std::uint16_t wall_material =
          w < walls.planes.size() ? walls.planes[w].material : walls.pipe->material;
      const PairConstants& pc = materials.pair(props.material[i], wall_material);
      ContactGeometry g{overlap, normal, state.velocity.get(i) + omega.cross(lever), radius,
                        props.mass[i]};
      Vec3 delta_t = contacts.tangential.get(c);
      const ContactForce f = hertz_mindlin_force(pc, g, delta_t, dt);
      contacts.tangential.set(c, delta_t);
      contacts.normal_force[c] = f.normal_force;
      force += f.force;
      torque += lever.cross(f.tangential) +
                rolling_torque(pc.rolling_friction, f.normal_force, radius, omega);
    }
    forces.force.set(i, force);
    forces.torque.set(i, torque);
  });
}

} // namespace elbow
