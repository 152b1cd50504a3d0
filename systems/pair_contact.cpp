// SPDX-License-Identifier: MIT
#include "systems/pair_contact.hpp"
#include "systems/pair_kernel.hpp"
#include "systems/parallel.hpp"
#include <atomic>

namespace elbow {

void pair_contact(const ParticleState& state, const ParticleProperties& props,
                  const MaterialTable& materials, const DemSettings& settings, NeighbourList& list,
                  ContactForces& forces) {
  const std::size_t n = state.size();
  list.max_overlap_ratio = 0.0;
  list.overlaps_over_limit = 0;
  if (list.offsets.size() != n + 1) { // no list (fewer than 2 particles)
    forces.reset(n);
    return;
  }
  forces.resize_for_overwrite(n); // every slot is written below
  const double dt = settings.dt, limit = settings.overlap_warning;
  const Vec3Array &x = state.position, &v = state.velocity, &w = state.angular_velocity;
  std::atomic<double> max_ratio{0.0}; // a max and a count: the same for any split
  std::atomic<std::uint64_t> over{0}, touching{0};
  // Dense when most entries touched at the last pass.
  const bool dense = 2 * list.touching_entries > list.size();
  // Rows of a range of particles. Entries that touch are packed into the lanes of a block
  // (in entry order), the vectorised kernel runs over runs of one material pair, and each
  // owner's forces are summed in row order (partner-id order, whatever the blocks).
  for_each_range(settings.parallel, n, [&](std::size_t p_begin, std::size_t p_end) {
    PairBlock b;
    std::uint32_t owner[pair_block], entry[pair_block];
    std::size_t lanes = 0;
    std::size_t summing = p_begin; // owner whose sums are being accumulated
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    double range_max = 0.0;
    std::uint64_t range_touching = 0;
    std::uint64_t range_over = 0;
    auto finish_rows_before = [&](std::size_t q) {
      for (; summing < q; ++summing) {
        forces.force.x[summing] = f[0], forces.force.y[summing] = f[1],
        forces.force.z[summing] = f[2];
        forces.torque.x[summing] = t[0], forces.torque.y[summing] = t[1],
        forces.torque.z[summing] = t[2];
        f[0] = f[1] = f[2] = t[0] = t[1] = t[2] = 0.0;
      }
    };
    auto run_block = [&] {
      for (std::size_t run = 0; run < lanes;) {
        auto constants = [&](std::size_t k) {
          return &materials.pair(props.material[owner[k]], props.material[list.partner[entry[k]]]);
        };
        const PairConstants* pc = constants(run);
        std::size_t stop = run + 1;
        while (stop < lanes && constants(stop) == pc)
          ++stop;
        contact_block(*pc, dt, run, stop, b);
        run = stop;
      }
      for (std::size_t k = 0; k < lanes; ++k) {
        const std::size_t e = entry[k];
        list.overlap[e] = b.overlap[k];
        list.tangential.x[e] = b.tx[k];
        list.tangential.y[e] = b.ty[k];
        list.tangential.z[e] = b.tz[k];
        finish_rows_before(owner[k]);
        f[0] += b.fx[k], f[1] += b.fy[k], f[2] += b.fz[k];
        t[0] += b.tix[k], t[1] += b.tiy[k], t[2] += b.tiz[k];
        if (owner[k] < list.partner[e]) { // each pair once
          const double ratio = b.overlap[k] / std::min(b.ra[k], b.rb[k]);
          range_max = std::max(range_max, ratio);
          range_over += ratio > limit;
        }
      }
      lanes = 0;
    };
    // Gather in two steps. First every entry's distance test: the entry is written to the
    // next lane, and the lane is kept (lanes += 1) only if the pair touches; an entry that
    // is apart gets overlap -1 and its history cleared. Then, for a full block, the rest of
    // the kept lanes' inputs. In a dense list (most entries touching, as in a packing) this
    // runs without data-dependent branches; in a sparse one (the dilute bend) apart
    // entries leave early. Both give the same values: the choice only changes the speed.
    auto gather_rest = [&] {
      for (std::size_t k = 0; k < lanes; ++k) {
        const std::size_t i = owner[k], e = entry[k], j = list.partner[e];
        b.ma[k] = props.mass[i];
        b.mb[k] = props.mass[j];
        b.ia[k] = props.inertia[i];
        b.ib[k] = props.inertia[j];
        b.vx[k] = v.x[i] - v.x[j];
        b.vy[k] = v.y[i] - v.y[j];
        b.vz[k] = v.z[i] - v.z[j];
        b.wax[k] = w.x[i], b.way[k] = w.y[i], b.waz[k] = w.z[i];
        b.wbx[k] = w.x[j], b.wby[k] = w.y[j], b.wbz[k] = w.z[j];
      }
      run_block();
    };
    for (std::size_t i = p_begin; i < p_end; ++i) {
      const double xi = x.x[i], yi = x.y[i], zi = x.z[i], ri = props.radius[i];
      for (std::size_t e = list.offsets[i]; e < list.offsets[i + 1]; ++e) {
        const std::size_t j = list.partner[e], k = lanes;
        const double dx = xi - x.x[j], dy = yi - x.y[j], dz = zi - x.z[j];
        const double rj = props.radius[j], reach = ri + rj;
        const bool touching = dx * dx + dy * dy + dz * dz < reach * reach;
        if (!dense && !touching) { // sparse lists: most entries are apart, so this is cheap
          if (list.overlap[e] > 0.0) list.tangential.set(e, Vec3::Zero()); // just ended
          list.overlap[e] = -1.0;
          continue;
        }
        owner[k] = std::uint32_t(i);
        entry[k] = std::uint32_t(e);
        b.dx[k] = dx, b.dy[k] = dy, b.dz[k] = dz;
        b.ra[k] = ri, b.rb[k] = rj;
        const double tx = list.tangential.x[e], ty = list.tangential.y[e],
                     tz = list.tangential.z[e];
        b.tx[k] = tx, b.ty[k] = ty, b.tz[k] = tz;
        list.tangential.x[e] = touching ? tx : 0.0;
        list.tangential.y[e] = touching ? ty : 0.0;
        list.tangential.z[e] = touching ? tz : 0.0;
        list.overlap[e] = -1.0;
        lanes += touching;
        range_touching += touching;
        if (lanes == pair_block) gather_rest();
      }
    }
    gather_rest();
    finish_rows_before(p_end);
    for (double seen = max_ratio.load();
         range_max > seen && !max_ratio.compare_exchange_weak(seen, range_max);) {
    }
    over += range_over;
    touching += range_touching;
  });
  list.max_overlap_ratio = max_ratio.load();
  list.overlaps_over_limit = over.load();
  list.touching_entries = touching.load();
}

} // namespace elbow
