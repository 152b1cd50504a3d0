// SPDX-License-Identifier: MIT
#include "systems/wall_contact.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/parallel.hpp"
#include "systems/wall_kernel.hpp"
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

// The contact work of the particles that may touch a wall, in two passes. Each particle's
// geometry is gathered one at a time (the planes, the pipe query, the history slots, the
// flags) and each touching contact becomes a lane of a block; then the law runs over the
// block (Hertz-Mindlin: systems/wall_kernel.hpp, vectorised and bitwise the scalar law; the
// linear law: the scalar law lane by lane), and each particle sums its lanes in wall order.
class WallBatch {
public:
  WallBatch(const WallContext& c, bool hertz) : c_(c), hertz_(hertz) {}

  // The contact work of particle i, deferred to the next flush (made before the block could
  // overflow: a particle's lanes stay in one block).
  void add(std::size_t i, bool pipe_skipped) {
    if (lanes_ + c_.walls.planes.size() + 1 > wall_block || owners_ == wall_block) flush();
    gather(i, pipe_skipped);
  }

  // The law over the lanes, then each particle's sums and contact history.
  void flush() {
    if (hertz_)
      wall_contact_block(c_.dt, lanes_, b_);
    else
      for (std::size_t k = 0; k < lanes_; ++k)
        scalar_lane(k);
    for (std::size_t o = 0; o < owners_; ++o) {
      const Owner& w = owner_[o];
      Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
      for (std::size_t k = w.first; k < w.end; ++k) {
        force += Vec3(b_.fx[k], b_.fy[k], b_.fz[k]);
        torque += Vec3(b_.qx[k], b_.qy[k], b_.qz[k]);
        if (slot_[k] < 0) continue; // beyond the slots: counted, force kept
        const std::size_t s = std::size_t(slot_[k]);
        c_.contacts.tangential.set(s, Vec3(b_.tx[k], b_.ty[k], b_.tz[k]));
        c_.contacts.normal_force[s] = b_.fn[k];
      }
      c_.forces.force.set(w.particle, force);
      c_.forces.torque.set(w.particle, torque);
    }
    lanes_ = owners_ = 0;
  }

private:
  struct Owner {
    std::size_t particle, first, end;
  };

  // Lane k by the scalar law of its pair (contact_force, rolling_resistance, rolling_torque).
  void scalar_lane(std::size_t k) {
    WallBlock& b = b_;
    const Vec3 normal(b.nx[k], b.ny[k], b.nz[k]), lever(b.lx[k], b.ly[k], b.lz[k]);
    const Vec3 omega(b.wx[k], b.wy[k], b.wz[k]);
    const ContactGeometry g{b.overlap[k], normal, Vec3(b.vx[k], b.vy[k], b.vz[k]), b.radius[k],
                            b.mass[k]};
    Vec3 delta_t(b.tx[k], b.ty[k], b.tz[k]);
    const ContactForce f = contact_force(*pair_[k], g, delta_t, c_.dt);
    const double roll = rolling_resistance(pair_[k]->rolling_friction, f.normal_force, b.spin[k],
                                           b.spin_per_torque[k]);
    const Vec3 torque = lever.cross(f.tangential) + rolling_torque(roll, b.radius[k], omega);
    b.fn[k] = f.normal_force;
    b.fx[k] = f.force.x(), b.fy[k] = f.force.y(), b.fz[k] = f.force.z();
    b.qx[k] = torque.x(), b.qy[k] = torque.y(), b.qz[k] = torque.z();
    b.tx[k] = delta_t.x(), b.ty[k] = delta_t.y(), b.tz[k] = delta_t.z();
  }

  void gather(std::size_t i, bool pipe_skipped) {
    const ParticleState& state = c_.state;
    const ParticleProperties& props = c_.props;
    WallContacts& contacts = c_.contacts;
    const Vec3 x = state.position.get(i);
    const double radius = props.radius[i];
    const Vec3 omega = state.angular_velocity.get(i);
    const Vec3 velocity = state.velocity.get(i);
    std::int16_t old_wall[slots];
    std::int8_t old_side[slots];
    Vec3 old_t[slots];
    for (std::size_t k = 0; k < slots; ++k) {
      old_wall[k] = contacts.wall[i * slots + k];
      old_side[k] = contacts.side[i * slots + k];
      old_t[k] = old_wall[k] >= 0 ? contacts.tangential.get(i * slots + k) : Vec3::Zero();
    }
    double max_overlap = -HUGE_VAL;
    std::uint8_t flags = pipe_skipped ? WallContacts::pipe_query_skipped : 0;
    std::size_t used = 0;
    const double spin = omega.norm();
    const double spin_per_torque = c_.dt * radius / props.inertia[i];
    const std::size_t first = lanes_;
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
      if (!continued && std::size_t(w) == c_.walls.planes.size())
        flags |= WallContacts::pipe_impact;
      const Vec3 normal = double(side) * wall_normal; // from the wall towards the centre
      const Vec3 lever = -(radius - overlap) * normal;
      const Vec3 contact_velocity = velocity + omega.cross(lever);
      if (lanes_ == wall_block) { // one sphere through more than 64 walls at once (only
        // coincident planes do that): beyond the block, counted with the slots' overflow
        c_.overflowed.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      const PairConstants& pc = c_.materials.pair(props.material[i], material);
      const std::size_t k = lanes_++;
      b_.overlap[k] = overlap;
      b_.nx[k] = normal.x(), b_.ny[k] = normal.y(), b_.nz[k] = normal.z();
      b_.lx[k] = lever.x(), b_.ly[k] = lever.y(), b_.lz[k] = lever.z();
      b_.vx[k] = contact_velocity.x(), b_.vy[k] = contact_velocity.y();
      b_.vz[k] = contact_velocity.z();
      b_.radius[k] = radius, b_.mass[k] = props.mass[i];
      b_.spin_per_torque[k] = spin_per_torque;
      b_.wx[k] = omega.x(), b_.wy[k] = omega.y(), b_.wz[k] = omega.z(), b_.spin[k] = spin;
      b_.youngs[k] = pc.effective_youngs, b_.shear[k] = pc.effective_shear;
      b_.beta[k] = pc.beta, b_.friction[k] = pc.friction;
      b_.rolling_friction[k] = pc.rolling_friction;
      b_.tx[k] = delta_t.x(), b_.ty[k] = delta_t.y(), b_.tz[k] = delta_t.z();
      pair_[k] = &pc;
      if (used == slots) {
        c_.overflowed.fetch_add(1, std::memory_order_relaxed); // count only: sums stay exact
        slot_[k] = -1;
        return;
      }
      const std::size_t s = i * slots + used++;
      slot_[k] = std::ptrdiff_t(s);
      contacts.wall[s] = w;
      contacts.side[s] = side;
    };
    const std::size_t planes = c_.walls.planes.size();
    for (std::size_t w = 0; w < planes; ++w) {
      const Plane& plane = c_.walls.planes[w];
      touch(std::int16_t(w), (x - plane.point).dot(plane.normal), plane.normal, plane.material);
    }
    if (c_.walls.pipe && pipe_skipped) {
      max_overlap = std::max(max_overlap, -contacts.clearance[i]); // see WallContacts
    } else if (c_.walls.pipe) {
      PipeWallPoint q;
      pipe_wall_query_within(*c_.walls.pipe, x, radius, q);
      if (q.signed_distance > radius) flags |= WallContacts::outside_pipe;
      const double gap = -q.signed_distance - radius; // surface to wall, inside the pipe
      contacts.clearance[i] = gap > 0.0 ? gap : -1.0;
      contacts.clearance_origin.set(i, x);
      if (std::abs(q.signed_distance) < radius)
        touch(std::int16_t(planes), -q.signed_distance, q.normal, c_.walls.pipe->material);
      else
        max_overlap = std::max(max_overlap, radius - std::abs(q.signed_distance));
    }
    for (std::size_t k = used; k < slots; ++k)
      contacts.wall[i * slots + k] = -1;
    contacts.max_overlap[i] = max_overlap;
    contacts.flags[i] = flags;
    if (lanes_ == first) { // touches nothing
      c_.forces.force.set(i, Vec3::Zero());
      c_.forces.torque.set(i, Vec3::Zero());
      return;
    }
    owner_[owners_++] = {i, first, lanes_};
  }

  const WallContext& c_;
  const bool hertz_;
  WallBlock b_;
  const PairConstants* pair_[wall_block];
  std::ptrdiff_t slot_[wall_block];
  Owner owner_[wall_block];
  std::size_t lanes_ = 0, owners_ = 0;
};

// Whether every pair uses Hertz-Mindlin (the vectorised block's law).
bool walls_all_hertz(const MaterialTable& materials) {
  return std::all_of(materials.pairs.begin(), materials.pairs.end(),
                     [](const PairConstants& p) { return p.model == ContactModel::hertz_mindlin; });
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
  const bool hertz = walls_all_hertz(materials);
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
        WallBatch batch(context, hertz);
        for (std::size_t i = begin; i < end; ++i) {
          const std::size_t k = i - begin;
          const bool had_contact = contacts.wall[i * slots] >= 0; // slots fill from the front
          const bool skipped = pipe && skip_pipe[k];
          if (had_contact || overlap[k] > 0.0 || (pipe && !skipped)) {
            batch.add(i, skipped);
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
        batch.flush();
      },
      chunk, LoopCost::compute);
  contacts.overflow += overflowed.load();
}

} // namespace elbow
