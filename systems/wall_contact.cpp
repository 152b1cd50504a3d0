// SPDX-License-Identifier: MIT
#include "systems/wall_contact.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace elbow {
namespace {

constexpr std::size_t slots = WallContacts::slots;
constexpr std::size_t chunk = 256; // particles screened together before any contact work

// Everything the contact work of one particle reads, bundled to keep signatures short.
struct WallContext {
  const ParticleState& state;
  const ParticleProperties& props;
  const Walls& walls;
  const MaterialTable& materials;
  double dt;
  WallContacts& contacts;
  WallForces& forces;
  std::atomic<std::uint64_t>& overflowed;
};

// Full Hertz-Mindlin contact work for particle i against every wall it may touch: the
// planes it touches, the pipe (queried unless `pipe_skipped`), and the history it had.
void resolve_particle(const WallContext& c, std::size_t i, bool pipe_skipped) {
  const ParticleState& state = c.state;
  const ParticleProperties& props = c.props;
  WallContacts& contacts = c.contacts;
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
  double max_overlap = -HUGE_VAL;
  std::uint8_t flags = pipe_skipped ? WallContacts::pipe_query_skipped : 0;
  std::size_t used = 0;
  const double spin = omega.norm();
  auto touch = [&](std::int16_t w, double d, const Vec3& wall_normal, std::uint16_t material) {
    const double overlap = radius - std::abs(d);
    max_overlap = std::max(max_overlap, overlap);
    if (overlap <= 0.0) return;
    const std::int8_t side = d >= 0.0 ? 1 : -1;
    Vec3 delta_t = Vec3::Zero();
    bool continued = false;
    for (std::size_t k = 0; k < slots; ++k)
      if (old_wall[k] == w) {
        delta_t = old_t[k];
        continued = true;
        if (old_side[k] != side) flags |= WallContacts::crossed_wall;
      }
    if (!continued && std::size_t(w) == c.walls.planes.size()) flags |= WallContacts::pipe_impact;
    const Vec3 normal = double(side) * wall_normal; // from the wall towards the centre
    const Vec3 lever = -(radius - overlap) * normal;
    const PairConstants& pc = c.materials.pair(props.material[i], material);
    const ContactGeometry g{overlap, normal, velocity + omega.cross(lever), radius, props.mass[i]};
    const ContactForce f = contact_force(pc, g, delta_t, c.dt);
    force += f.force;
    const double k = rolling_resistance(pc.rolling_friction, f.normal_force, spin,
                                        c.dt * radius / props.inertia[i]);
    torque += lever.cross(f.tangential) + rolling_torque(k, radius, omega);
    if (used == slots) {
      c.overflowed.fetch_add(1, std::memory_order_relaxed); // count only: sums stay exact
      return;
    }
    const std::size_t s = i * slots + used++;
    contacts.wall[s] = w;
    contacts.side[s] = side;
    contacts.tangential.set(s, delta_t);
    contacts.normal_force[s] = f.normal_force;
  };
  const std::size_t planes = c.walls.planes.size();
  for (std::size_t w = 0; w < planes; ++w) {
    const Plane& plane = c.walls.planes[w];
    touch(std::int16_t(w), (x - plane.point).dot(plane.normal), plane.normal, plane.material);
  }
  if (c.walls.pipe && pipe_skipped) {
    max_overlap = std::max(max_overlap, -contacts.clearance[i]); // see WallContacts
  } else if (c.walls.pipe) {
    PipeWallPoint q;
    pipe_wall_query_within(*c.walls.pipe, x, radius, q);
    if (q.signed_distance > radius) flags |= WallContacts::outside_pipe;
    const double gap = -q.signed_distance - radius; // surface to wall, inside the pipe
    contacts.clearance[i] = gap > 0.0 ? gap : -1.0;
    contacts.clearance_origin.set(i, x);
    if (std::abs(q.signed_distance) < radius)
      touch(std::int16_t(planes), -q.signed_distance, q.normal, c.walls.pipe->material);
    else
      max_overlap = std::max(max_overlap, radius - std::abs(q.signed_distance));
  }
  for (std::size_t k = used; k < slots; ++k)
    contacts.wall[i * slots + k] = -1;
  contacts.max_overlap[i] = max_overlap;
  contacts.flags[i] = flags;
  c.forces.force.set(i, force);
  c.forces.torque.set(i, torque);
}

} // namespace

void wall_contact(const ParticleState& state, const ParticleProperties& props, const Walls& walls,
                  const MaterialTable& materials, const DemSettings& settings,
                  WallContacts& contacts, WallForces& forces) {
  const std::size_t n = state.size();
  if (contacts.particles() != n) // the particle-row registry keeps them aligned
    throw std::logic_error("wall_contact: WallContacts rows do not match the particles");
  forces.resize_for_overwrite(n);           // every slot is written below
  std::atomic<std::uint64_t> overflowed{0}; // rare: contention does not matter
  const WallContext context{state,       props,    walls,  materials,
                            settings.dt, contacts, forces, overflowed};
  const bool pipe = walls.pipe.has_value();
  const std::size_t chunks = (n + chunk - 1) / chunk;
  for_each_slot(
      settings.parallel, chunks,
      [&](std::size_t c) {
        const std::size_t begin = c * chunk, end = std::min(n, begin + chunk);
        // Screening, branch-free over the chunk: the largest signed overlap over the planes
        // and the pipe's clearance (while a particle stays within the sphere of clearance
        // it cannot touch the pipe: no query). A particle that touches nothing and had no
        // wall contact gets zero force without any contact work.
        double overlap[chunk];
        bool skip_pipe[chunk];
        const double *x = state.position.x.data(), *y = state.position.y.data(),
                     *z = state.position.z.data(), *r = props.radius.data();
        for (std::size_t i = begin; i < end; ++i)
          overlap[i - begin] = -HUGE_VAL;
        for (const Plane& plane : walls.planes) {
          // The same expression as the contact work's (x - point) . normal.
          const double nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z();
          const double px = plane.point.x(), py = plane.point.y(), pz = plane.point.z();
          for (std::size_t i = begin; i < end; ++i) {
            const double d = (x[i] - px) * nx + (y[i] - py) * ny + (z[i] - pz) * nz;
            overlap[i - begin] = std::max(overlap[i - begin], r[i] - std::abs(d));
          }
        }
        if (pipe) {
          const double *ox = contacts.clearance_origin.x.data(),
                       *oy = contacts.clearance_origin.y.data(),
                       *oz = contacts.clearance_origin.z.data(), *clear = contacts.clearance.data();
          for (std::size_t i = begin; i < end; ++i) {
            const double dx = x[i] - ox[i], dy = y[i] - oy[i], dz = z[i] - oz[i];
            const double moved_sq = dx * dx + dy * dy + dz * dz;
            skip_pipe[i - begin] = clear[i] > 0.0 && moved_sq < clear[i] * clear[i];
          }
        }
        for (std::size_t i = begin; i < end; ++i) {
          const std::size_t k = i - begin;
          const bool had_contact = contacts.wall[i * slots] >= 0; // slots fill from the front
          const bool skipped = pipe && skip_pipe[k];
          if (had_contact || overlap[k] > 0.0 || (pipe && !skipped)) {
            resolve_particle(context, i, skipped);
            continue;
          }
          // No contact.
          double max_overlap = overlap[k];
          if (skipped) max_overlap = std::max(max_overlap, -contacts.clearance[i]);
          contacts.max_overlap[i] = max_overlap;
          contacts.flags[i] = skipped ? WallContacts::pipe_query_skipped : 0;
          forces.force.set(i, Vec3::Zero());
          forces.torque.set(i, Vec3::Zero());
        }
      },
      chunk, LoopCost::compute);
  contacts.overflow += overflowed.load();
}

} // namespace elbow
