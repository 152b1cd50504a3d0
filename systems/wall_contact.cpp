// SPDX-License-Identifier: MIT
#include "systems/wall_contact.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <atomic>

namespace elbow {

void wall_contact(const ParticleState& state, const ParticleProperties& props, const Walls& walls,
                  const MaterialTable& materials, const DemSettings& settings,
                  WallContacts& contacts, WallForces& forces) {
  constexpr std::size_t slots = WallContacts::slots;
  const std::size_t n = state.size();
  const std::size_t planes = walls.planes.size();
  contacts.resize(n);
  forces.resize_for_overwrite(n); // every slot is written below
  const double dt = settings.dt;
  std::atomic<std::uint64_t> overflowed{0}; // rare: contention does not matter
  for_each_slot(n, [&](std::size_t i) {
    const Vec3 x = state.position.get(i);
    const double radius = props.radius[i];
    const Vec3 omega = state.angular_velocity.get(i);
    const Vec3 velocity = state.velocity.get(i);
    // The previous slots of this particle; rewritten below in wall order.
    std::int16_t old_wall[slots];
    std::int8_t old_side[slots];
    Vec3 old_t[slots];
    for (std::size_t k = 0; k < slots; ++k) {
      old_wall[k] = contacts.wall[i * slots + k];
      old_side[k] = contacts.side[i * slots + k];
      old_t[k] = old_wall[k] >= 0 ? contacts.tangential.get(i * slots + k) : Vec3::Zero();
    }
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    double max_overlap = -1e300;
    std::uint8_t flags = 0;
    std::size_t used = 0;
    auto touch = [&](std::int16_t w, double d, const Vec3& wall_normal, std::uint16_t material) {
      const double overlap = radius - std::abs(d);
      max_overlap = std::max(max_overlap, overlap);
      if (overlap <= 0.0) return;
      const std::int8_t side = d >= 0.0 ? 1 : -1;
      Vec3 delta_t = Vec3::Zero();
      for (std::size_t k = 0; k < slots; ++k)
        if (old_wall[k] == w) {
          delta_t = old_t[k];
          if (old_side[k] != side) flags |= WallContacts::crossed_wall;
        }
      const Vec3 normal = double(side) * wall_normal; // from the wall towards the centre
      const Vec3 lever = -(radius - overlap) * normal;
      const PairConstants& pc = materials.pair(props.material[i], material);
      const ContactGeometry g{overlap, normal, velocity + omega.cross(lever), radius, props.mass[i]};
      const ContactForce f = hertz_mindlin_force(pc, g, delta_t, dt);
      force += f.force;
      const double k = rolling_resistance(pc.rolling_friction, f.normal_force, omega.norm(),
                                          dt * radius / props.inertia[i]);
      torque += lever.cross(f.tangential) + rolling_torque(k, radius, omega);
      if (used == slots) {
        overflowed.fetch_add(1, std::memory_order_relaxed); // count only: sums stay exact
        return;
      }
      const std::size_t c = i * slots + used++;
      contacts.wall[c] = w;
      contacts.side[c] = side;
      contacts.tangential.set(c, delta_t);
      contacts.normal_force[c] = f.normal_force;
    };
    for (std::size_t w = 0; w < planes; ++w) {
      const Plane& plane = walls.planes[w];
      touch(std::int16_t(w), (x - plane.point).dot(plane.normal), plane.normal, plane.material);
    }
    if (walls.pipe) {
      const double clear = contacts.clearance[i];
      const bool far = clear > 0.0 && (x - contacts.clearance_origin.get(i)).squaredNorm() < clear * clear;
      if (far) {
        // Still inside the sphere of clearance: no contact is possible (same forces as a query).
        flags |= WallContacts::pipe_query_skipped;
        max_overlap = std::max(max_overlap, -clear + (x - contacts.clearance_origin.get(i)).norm());
      } else {
        PipeWallPoint q;
        pipe_wall_query_within(*walls.pipe, x, radius, q);
        if (q.signed_distance > radius) flags |= WallContacts::outside_pipe;
        const double gap = -q.signed_distance - radius; // surface to wall, inside the pipe
        contacts.clearance[i] = gap > 0.0 ? gap : -1.0;
        contacts.clearance_origin.set(i, x);
        if (std::abs(q.signed_distance) < radius)
          touch(std::int16_t(planes), -q.signed_distance, q.normal, walls.pipe->material);
        else
          max_overlap = std::max(max_overlap, radius - std::abs(q.signed_distance));
      }
    }
    for (std::size_t k = used; k < slots; ++k) contacts.wall[i * slots + k] = -1;
    contacts.max_overlap[i] = max_overlap;
    contacts.flags[i] = flags;
    forces.force.set(i, force);
    forces.torque.set(i, torque);
  });
  contacts.overflow += overflowed.load();

}

} // namespace elbow
