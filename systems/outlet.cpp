// SPDX-License-Identifier: MIT
#include "systems/outlet.hpp"
#include "systems/flag_scan.hpp"
#include "systems/parallel.hpp"
#include <algorithm>

namespace elbow {
namespace {

// Past the open face at `point` (outward normal `out`), within a pipe diameter of its axis.
bool beyond_face(const Vec3& x, const Vec3& point, const Vec3& out, double pipe_radius) {
  const Vec3 d = x - point;
  const double along = d.dot(out);
  if (along <= 0.0) return false; // the usual case: upstream of the face
  return (d - along * out).squaredNorm() < 4.0 * pipe_radius * pipe_radius;
}

} // namespace

char leaving_reason(const PipeSystem& pipe, const Vec3& x, bool flagged_outside) {
  if (beyond_face(x, pipe.outlet_point, pipe.outlet_axis, pipe.radius)) return 1;
  if (beyond_face(x, pipe.inlet_point, -pipe.inlet_axis, pipe.radius)) return 2;
  return flagged_outside ? 3 : 0;
}

void screen_open_faces(const OpenFaceScreen& screen, const ParticleState& state,
                       const WallContacts& wall_contacts, std::size_t begin, std::size_t end,
                       char* near) {
  // Local copies and raw pointers: a char store may alias anything, so without them the
  // compiler reloads every pointer and constant per particle and the loop stays scalar.
  const OpenFaceScreen s = screen;
  const double *x = state.position.x.data(), *y = state.position.y.data(),
               *z = state.position.z.data();
  for (std::size_t i = begin; i < end; ++i)
    near[i - begin] = char(s.near_open_face(x[i], y[i], z[i]));
  const std::uint8_t* flags = wall_contacts.flags.data();
  const std::size_t flagged_end = std::min(end, wall_contacts.particles());
  for (std::size_t i = begin; i < flagged_end; ++i)
    near[i - begin] |= char((flags[i] & WallContacts::outside_pipe) != 0);
}

std::vector<char> leaving_reasons(const PipeSystem& pipe, const ParallelPolicy& parallel,
                                  const ParticleState& state, const WallContacts& wall_contacts) {
  const std::size_t n = state.size();
  // 1 outlet, 2 inlet, 3 escaped. The branch-free screen first; the exact tests only for
  // the particles it passes.
  std::vector<char> reason(n, 0);
  const std::size_t flagged_walls = std::min(n, wall_contacts.particles());
  const OpenFaceScreen screen(pipe);
  for_each_range(parallel, n, [&](std::size_t begin, std::size_t end) {
    char* r = reason.data();
    screen_open_faces(screen, state, wall_contacts, begin, end, r + begin);
    for_each_flagged(r, begin, end, [&](std::size_t i) {
      r[i] = leaving_reason(pipe, state.position.get(i),
                            i < flagged_walls &&
                                (wall_contacts.flags[i] & WallContacts::outside_pipe));
    });
  });
  return reason;
}

void outlet_removal(const Walls& walls, const DemSettings& settings, const DemClock& clock,
                    ParticleRows rows, ParticleCounts& counts, Diagnostics& diagnostics) {
  if (!walls.pipe) return;
  const ParticleState& state = rows.get<ParticleState>();
  const ParticleProperties& props = rows.get<ParticleProperties>();
  const std::size_t n = state.size();
  const std::vector<char> reason =
      leaving_reasons(*walls.pipe, settings.parallel, state, rows.get<WallContacts>());
  std::size_t removed = 0;
  for_each_flagged(reason.data(), 0, n, [&](std::size_t i) {
    ++removed;
    if (reason[i] == 1) {
      ++counts.removed_outlet;
      const double residence = clock.time - props.birth_time[i];
      counts.residence_sum += residence;
      counts.residence_sum_sq += residence * residence;
      counts.residence_max = std::max(counts.residence_max, residence);
    }
    if (reason[i] == 2) ++counts.removed_inlet;
    if (reason[i] == 3) {
      ++counts.escaped;
      diagnostics.add({"escape", props.id[i], clock.step, clock.time, state.position.get(i),
                       state.velocity.get(i), "outside the pipe by more than a radius (removed)",
                       0.0});
    }
  });
  if (removed == 0) return;
  remove_particle_rows(rows, reason);
}

} // namespace elbow
