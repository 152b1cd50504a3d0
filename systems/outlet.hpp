// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/diagnostics.hpp"
#include "components/particle_rows.hpp"
#include "components/population.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Why the particle at x leaves the pipe at the end of this step: 0 stays, 1 past the outlet
// face, 2 back out of the open inlet face, 3 outside the pipe by more than its radius
// (flagged_outside: its wall contacts found it outside).
char leaving_reason(const PipeSystem& pipe, const Vec3& x, bool flagged_outside);
// The reasons of particles [begin, end) into reason[i - begin]: the screen over the range
// (vectorised), then leaving_reason for the few it passes. Shared by outlet_removal and
// coupling_pay_leaving.
void leaving_reasons_of_range(const PipeSystem& pipe, const ParticleState& state,
                              const WallContacts& wall_contacts, std::size_t begin, std::size_t end,
                              char* reason);
// All particles' reasons.
std::vector<char> leaving_reasons(const PipeSystem& pipe, const ParallelPolicy& parallel,
                                  const ParticleState& state, const WallContacts& wall_contacts);

// Removes particles whose centre has passed the outlet face (or fallen back out of the
// open inlet face), and particles outside the pipe by more than their radius (escaped:
// recorded with id, place and step). Every per-particle component is compacted alike.
void outlet_removal(const Walls& walls, const DemSettings& settings, const DemClock& clock,
                    ParticleRows rows, ParticleCounts& counts, Diagnostics& diagnostics);

} // namespace elbow
