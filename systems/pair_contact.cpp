// SPDX-License-Identifier: MIT
#include "systems/pair_contact.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/parallel.hpp"

namespace elbow {

void pair_contact(const ParticleState& state, const ParticleProperties& props,
                  const MaterialTable& materials, const DemSettings& settings,
                  NeighbourList& list, ContactForces& forces) {
  const std::size_t n = state.size();
  const std::size_t m = list.size();
  const double dt = settings.dt;
  for_each_slot(m, [&](std::size_t e) {
    const std::uint32_t a = list.i[e], b = list.j[e];
    const Vec3 d = state.position.get(a) - state.position.get(b);
    const double ra = props.radius[a], rb = props.radius[b];
    const double dist_sq = d.squaredNorm();
    const double reach = ra + rb;
    if (dist_sq >= reach * reach) {
      // Apart: the gather skips this entry; only a contact that just ended needs clearing.
      if (list.overlap[e] > 0.0) {
        list.normal_force[e] = 0.0;
        list.tangential.set(e, Vec3::Zero());
      }
      list.overlap[e] = -1.0;
      return;
    }
    const double dist = std::sqrt(dist_sq);
    const double overlap = reach - dist;
    list.overlap[e] = overlap;
    const Vec3 normal = dist > 0.0 ? Vec3(d / dist) : Vec3(0, 0, 1);
    const Vec3 lever_a = -(ra - 0.5 * overlap) * normal;
    const Vec3 lever_b = (rb - 0.5 * overlap) * normal;
    const Vec3 wa = state.angular_velocity.get(a), wb = state.angular_velocity.get(b);
    const Vec3 v_rel = state.velocity.get(a) + wa.cross(lever_a) -
                       (state.velocity.get(b) + wb.cross(lever_b));
    const double r_eff = ra * rb / (ra + rb);
    const double m_eff = props.mass[a] * props.mass[b] / (props.mass[a] + props.mass[b]);
    const PairConstants& pc = materials.pair(props.material[a], props.material[b]);
    Vec3 delta_t = list.tangential.get(e);
    const ContactForce f =
        hertz_mindlin_force(pc, {overlap, normal, v_rel, r_eff, m_eff}, delta_t, dt);
    list.tangential.set(e, delta_t);
    list.normal_force[e] = f.normal_force;
    list.force_on_i.set(e, f.force);
    const Vec3 w_rel = wa - wb;
    const double k = rolling_resistance(pc.rolling_friction, f.normal_force, w_rel.norm(),
                                        dt * (ra / props.inertia[a] + rb / props.inertia[b]));
    list.torque_on_i.set(e, lever_a.cross(f.tangential) + rolling_torque(k, ra, w_rel));
    list.torque_on_j.set(e, lever_b.cross(-f.tangential) + rolling_torque(k, rb, -w_rel));
  });

  if (list.particle_offsets.size() != n + 1) { // no list (fewer than 2 particles)
    forces.reset(n);
    return;
  }
  forces.resize_for_overwrite(n); // every slot is written below
  for_each_slot(n, [&](std::size_t p) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (auto k = list.particle_offsets[p]; k < list.particle_offsets[p + 1]; ++k) {
      const std::uint32_t e = list.particle_entries[k];
      if (list.overlap[e] <= 0.0) continue;
      if (list.i[e] == p) {
        f += list.force_on_i.get(e);
        t += list.torque_on_i.get(e);
      } else {
        f -= list.force_on_i.get(e);
        t += list.torque_on_j.get(e);
      }
    }
    forces.force.set(p, f);
    forces.torque.set(p, t);
  });
}

} // namespace elbow
