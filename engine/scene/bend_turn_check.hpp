// SPDX-License-Identifier: MIT
// A bend's `turn` must be perpendicular to the pipe axis arriving at the bend. build_pipe
// (components/pipe_geometry.hpp) checks it once; this says so at the turn's own line, with
// the perpendicular vector nearest to what was typed.
#pragma once
#include "components/vec3.hpp"
#include <string>

namespace elbow {

// `turn` as typed, the unit axis arriving at the bend, and the cosine between them.
std::string bend_turn_message(const Vec3& turn, const Vec3& axis, double cosine);

} // namespace elbow
