// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/diagnostics.hpp"
#include "components/particle_rows.hpp"
#include "components/population.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Why each particle leaves the pipe at the end of this step: 0 stays, 1 past the outlet
// face, 2 back out of the open inlet face, 3 outside the pipe by more than its radius.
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

// The screen over particles [begin, end): near[i - begin] is nonzero where particle i is
// near an open face or flagged outside the pipe by its wall contacts (the only particles
// that can leave this step). Vectorised; shared by outlet_removal and coupling_pay_leaving.
void screen_open_faces(const OpenFaceScreen& screen, const ParticleState& state,
                       const WallContacts& wall_contacts, std::size_t begin, std::size_t end,
                       char* near);

// The same for one particle at x (flagged_outside: its wall contacts found it outside).
char leaving_reason(const PipeSystem& pipe, const Vec3& x, bool flagged_outside);
std::vector<char> leaving_reasons(const PipeSystem& pipe, const ParallelPolicy& parallel,
                                  const ParticleState& state, const WallContacts& wall_contacts);

// Removes particles whose centre has passed the outlet face (or fallen back out of the
// open inlet face), and particles outside the pipe by more than their radius (escaped:
// recorded with id, place and step). Every per-particle component is compacted alike.
void outlet_removal(const Walls& walls, const DemSettings& settings, const DemClock& clock,
                    ParticleRows rows, ParticleCounts& counts, Diagnostics& diagnostics);

} // namespace elbow
