// SPDX-License-Identifier: MIT
#include "systems/pair_contact.hpp"
#include "systems/pair_kernel.hpp"
#include "systems/parallel.hpp"

namespace elbow {

void pair_contact(const ParticleState& state, const ParticleProperties& props,
                  const MaterialTable& materials, const DemSettings& settings,
                  NeighbourList& list, ContactForces& forces) {
  const std::size_t n = state.size();
  const std::size_t m = list.size();
  const double dt = settings.dt;
  const Vec3Array &x = state.position, &v = state.velocity, &w = state.angular_velocity;
  // Pairs in blocks: gather each pair's inputs into lanes, run the vectorised kernel over
  // runs of one material pair, scatter the results back to the pair's entry.
  for_each_range(m, [&](std::size_t begin, std::size_t end) {
    PairBlock b;
    for (std::size_t first = begin; first < end; first += pair_block) {
      const std::size_t count = std::min(pair_block, end - first);
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t e = first + k;
        const std::uint32_t i = list.i[e], j = list.j[e];
        b.dx[k] = x.x[i] - x.x[j];
        b.dy[k] = x.y[i] - x.y[j];
        b.dz[k] = x.z[i] - x.z[j];
        b.ra[k] = props.radius[i];
        b.rb[k] = props.radius[j];
        b.ma[k] = props.mass[i];
        b.mb[k] = props.mass[j];
        b.ia[k] = props.inertia[i];
        b.ib[k] = props.inertia[j];
        b.vx[k] = v.x[i] - v.x[j];
        b.vy[k] = v.y[i] - v.y[j];
        b.vz[k] = v.z[i] - v.z[j];
        b.wax[k] = w.x[i], b.way[k] = w.y[i], b.waz[k] = w.z[i];
        b.wbx[k] = w.x[j], b.wby[k] = w.y[j], b.wbz[k] = w.z[j];
        b.tx[k] = list.tangential.x[e];
        b.ty[k] = list.tangential.y[e];
        b.tz[k] = list.tangential.z[e];
      }
      for (std::size_t run = 0; run < count;) {
        const PairConstants* pc = &materials.pair(props.material[list.i[first + run]],
                                                  props.material[list.j[first + run]]);
        std::size_t stop = run + 1;
        while (stop < count && &materials.pair(props.material[list.i[first + stop]],
                                               props.material[list.j[first + stop]]) == pc)
          ++stop;
        hertz_mindlin_block(*pc, dt, run, stop, b);
        run = stop;
      }
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t e = first + k;
        list.overlap[e] = b.overlap[k];
        list.normal_force[e] = b.fn[k];
        list.tangential.x[e] = b.tx[k];
        list.tangential.y[e] = b.ty[k];
        list.tangential.z[e] = b.tz[k];
        list.force_on_i.x[e] = b.fx[k];
        list.force_on_i.y[e] = b.fy[k];
        list.force_on_i.z[e] = b.fz[k];
        list.torque_on_i.x[e] = b.tix[k];
        list.torque_on_i.y[e] = b.tiy[k];
        list.torque_on_i.z[e] = b.tiz[k];
        list.torque_on_j.x[e] = b.tjx[k];
        list.torque_on_j.y[e] = b.tjy[k];
        list.torque_on_j.z[e] = b.tjz[k];
      }
    }
  });

  if (list.particle_offsets.size() != n + 1) { // no list (fewer than 2 particles)
    forces.reset(n);
    return;
  }
  forces.resize_for_overwrite(n); // every slot is written below
  // Each particle sums its touching pairs in partner-id order (independent of slots).
  for_each_slot(n, [&](std::size_t p) {
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    for (auto k = list.particle_offsets[p]; k < list.particle_offsets[p + 1]; ++k) {
      const std::uint32_t e = list.particle_entries[k];
      if (list.overlap[e] <= 0.0) continue;
      const bool is_i = list.i[e] == p;
      const double sign = is_i ? 1.0 : -1.0;
      const Vec3Array& torque = is_i ? list.torque_on_i : list.torque_on_j;
      f[0] += sign * list.force_on_i.x[e];
      f[1] += sign * list.force_on_i.y[e];
      f[2] += sign * list.force_on_i.z[e];
      t[0] += torque.x[e];
      t[1] += torque.y[e];
      t[2] += torque.z[e];
    }
    forces.force.x[p] = f[0], forces.force.y[p] = f[1], forces.force.z[p] = f[2];
    forces.torque.x[p] = t[0], forces.torque.y[p] = t[1], forces.torque.z[p] = t[2];
  });
}

} // namespace elbow
