// SPDX-License-Identifier: MIT
#pragma once
#include "components/contacts.hpp"
#include "components/materials.hpp"
#include "components/particles.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// Hertz-Mindlin particle-wall contacts against every plane and the pipe (walls are
// two-sided: a centre that crossed a wall is pushed on through, as in EDEM).
void wall_contact(const ParticleState& state, const ParticleProperties& props, const Walls& walls,
                  const MaterialTable& materials, const DemSettings& settings,
                  WallContacts& contacts, WallForces& forces);

// Signed distance of point p from wall surface w: > 0 on the side the normal points to
// (planes) or inside the pipe; also returns the unit normal pointing to that side.
double wall_side_distance(const Walls& walls, std::size_t w, const Vec3& p, Vec3& normal);

} // namespace elbow
