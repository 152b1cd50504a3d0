// SPDX-License-Identifier: MIT
#include "systems/pair_contact.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/parallel.hpp"
#include <algorithm>

namespace elbow {
namespace {

std::pair<std::uint64_t, std::uint64_t> id_key(std::uint64_t a, std::uint64_t b) {
  return a < b ? std::pair{a, b} : std::pair{b, a};
}

// Copies the tangential history of contacts that persist from `old` (by id pair).
void carry_history(const PairContacts& old, PairContacts& now) {
  std::vector<std::pair<std::pair<std::uint64_t, std::uint64_t>, std::uint32_t>> index(old.size());
  for (std::size_t c = 0; c < old.size(); ++c)
    index[c] = {id_key(old.id_i[c], old.id_j[c]), std::uint32_t(c)};
  std::sort(index.begin(), index.end());
  for_each_slot(now.size(), [&](std::size_t c) {
    const auto key = id_key(now.id_i[c], now.id_j[c]);
    auto it = std::lower_bound(index.begin(), index.end(), key,
                               [](const auto& e, const auto& k) { return e.first < k; });
    Vec3 t = Vec3::Zero();
    if (it != index.end() && it->first == key) {
      t = old.tangential.get(it->second);
      if (old.id_i[it->second] != now.id_i[c]) t = -t; // history stored from i's side
    }
    now.tangential.set(c, t);
  });
}

} // namespace

void pair_contact(const ParticleState& state, const ParticleProperties& props,
                  const MaterialTable& materials, const DemSettings& settings,
                  const NeighbourPairs& pairs, PairContacts& contacts, ContactForces& forces) {
  const std::size_t n = state.size();
  const std::size_t m = pairs.size();
  PairContacts now;
  now.i = pairs.i;
  now.j = pairs.j;
  now.id_i.resize(m);
  now.id_j.resize(m);
  for (std::size_t c = 0; c < m; ++c) {
    now.id_i[c] = props.id[now.i[c]];
    now.id_j[c] = props.id[now.j[c]];
  }
  now.tangential.resize(m);
  carry_history(contacts, now);
  now.overlap.resize(m);
  now.normal_force.resize(m);
  now.force_on_i.resize(m);
  now.torque_on_i.resize(m);
  now.torque_on_j.resize(m);

  const double dt = settings.dt;
  for_each_slot(m, [&](std::size_t c) {
    const std::uint32_t a = now.i[c], b = now.j[c];
    const Vec3 d = state.position.get(a) - state.position.get(b);
    const double dist = d.norm();
    const double ra = props.radius[a], rb = props.radius[b];
    const double overlap = ra + rb - dist;
    now.overlap[c] = overlap;
    const Vec3 normal = dist > 0.0 ? Vec3(d / dist) : Vec3(0, 0, 1);
    const Vec3 lever_a = -(ra - 0.5 * overlap) * normal;
    const Vec3 lever_b = (rb - 0.5 * overlap) * normal;
    const Vec3 wa = state.angular_velocity.get(a), wb = state.angular_velocity.get(b);
    const Vec3 v_rel = state.velocity.get(a) + wa.cross(lever_a) -
                       (state.velocity.get(b) + wb.cross(lever_b));
    const double r_eff = ra * rb / (ra + rb);
    const double m_eff = props.mass[a] * props.mass[b] / (props.mass[a] + props.mass[b]);
    const PairConstants& pc = materials.pair(props.material[a], props.material[b]);
    Vec3 delta_t = now.tangential.get(c);
    const ContactForce f = hertz_mindlin_force(pc, {overlap, normal, v_rel, r_eff, m_eff}, delta_t, dt);
    now.tangential.set(c, delta_t);
    now.normal_force[c] = f.normal_force;
    now.force_on_i.set(c, f.force);
    const Vec3 w_rel = wa - wb;
    now.torque_on_i.set(c, lever_a.cross(f.tangential) +
                               rolling_torque(pc.rolling_friction, f.normal_force, ra, w_rel));
    now.torque_on_j.set(c, lever_b.cross(-f.tangential) +
                               rolling_torque(pc.rolling_friction, f.normal_force, rb, -w_rel));
  });

  // CSR of each particle's contacts, in contact order.
  now.particle_offsets.assign(n + 1, 0);
  for (std::size_t c = 0; c < m; ++c) {
    ++now.particle_offsets[now.i[c] + 1];
    ++now.particle_offsets[now.j[c] + 1];
  }
  for (std::size_t p = 0; p < n; ++p) now.particle_offsets[p + 1] += now.particle_offsets[p];
  now.particle_contacts.resize(2 * m);
  std::vector<std::uint32_t> fill(now.particle_offsets.begin(), now.particle_offsets.end() - 1);
  for (std::size_t c = 0; c < m; ++c) {
    now.particle_contacts[fill[now.i[c]]++] = std::uint32_t(c);
    now.particle_contacts[fill[now.j[c]]++] = std::uint32_t(c);
  }

  forces.reset(n);
  for_each_slot(n, [&](std::size_t p) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (auto k = now.particle_offsets[p]; k < now.particle_offsets[p + 1]; ++k) {
      const std::uint32_t c = now.particle_contacts[k];
      if (now.i[c] == p) {
        f += now.force_on_i.get(c);
        t += now.torque_on_i.get(c);
      } else {
        f -= now.force_on_i.get(c);
        t += now.torque_on_j.get(c);
      }
    }
    forces.force.set(p, f);
    forces.torque.set(p, t);
  });
  contacts = std::move(now);
}

} // namespace elbow
