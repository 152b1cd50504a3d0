// SPDX-License-Identifier: MIT
#include "systems/outlet.hpp"
#include "systems/flag_scan.hpp"
#include "systems/parallel.hpp"
#include <algorithm>

namespace elbow {
namespace {

// The branch-free screen before the exact test: a centre past either open face's plane
// moved a pipe radius inwards (so rounding can never hide a particle past a face).
struct OpenFaceScreen {
  Vec3 outlet_axis, inlet_axis;
  double outlet_offset, inlet_offset;
  explicit OpenFaceScreen(const PipeSystem& pipe)
      : outlet_axis(pipe.outlet_axis), inlet_axis(pipe.inlet_axis),
        outlet_offset(pipe.outlet_point.dot(pipe.outlet_axis) - pipe.radius),
        inlet_offset(pipe.inlet_point.dot(pipe.inlet_axis) + pipe.radius) {}
  bool near_open_face(double x, double y, double z) const {
    return (x * outlet_axis.x() + y * outlet_axis.y() + z * outlet_axis.z() > outlet_offset) |
           (x * inlet_axis.x() + y * inlet_axis.y() + z * inlet_axis.z() < inlet_offset);
  }
};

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

void leaving_reasons_of_range(const PipeSystem& pipe, const ParticleState& state,
                              const WallContacts& wall_contacts, std::size_t begin, std::size_t end,
                              char* reason) {
  // The screen first: a local copy and raw pointers, since a char store may alias anything
  // and would otherwise make the compiler reload every pointer per particle (scalar loop).
  const OpenFaceScreen screen(pipe);
  const double *x = state.position.x.data(), *y = state.position.y.data(),
               *z = state.position.z.data();
  for (std::size_t i = begin; i < end; ++i)
    reason[i - begin] = char(screen.near_open_face(x[i], y[i], z[i]));
  const std::uint8_t* flags = wall_contacts.flags.data();
  const std::size_t flagged_end = std::min(end, wall_contacts.particles());
  for (std::size_t i = begin; i < flagged_end; ++i)
    reason[i - begin] |= char((flags[i] & WallContacts::outside_pipe) != 0);
  // Then the exact test for the few it passed.
  for_each_flagged(reason, 0, end - begin, [&](std::size_t k) {
    const std::size_t i = begin + k;
    const bool outside = i < flagged_end && (flags[i] & WallContacts::outside_pipe);
    reason[k] = leaving_reason(pipe, state.position.get(i), outside);
  });
}

std::vector<char> leaving_reasons(const PipeSystem& pipe, const ParallelPolicy& parallel,
                                  const ParticleState& state, const WallContacts& wall_contacts) {
  std::vector<char> reason(state.size(), 0);
  for_each_range(parallel, state.size(), [&](std::size_t begin, std::size_t end) {
    leaving_reasons_of_range(pipe, state, wall_contacts, begin, end, reason.data() + begin);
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
