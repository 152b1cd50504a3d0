// SPDX-License-Identifier: MIT
// The pipe's wall surface for ParaView: quadrilaterals on the analytic geometry
// (components/pipe_geometry.hpp), legs and bends, written as DIR/pipe.h5 + DIR/pipe.xdmf so
// that particles and gas can be seen inside their pipe.
#pragma once
#include "components/pipe_geometry.hpp"
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace elbow {

struct PipeSurface {
  std::vector<Vec3> points;                       // every point lies on the wall
  std::vector<std::array<std::int64_t, 4>> quads; // point indices; right-handed normal points out
};

// Rings of `around` points; a leg is one band of quads, a bend one band per `bend_step`
// radians of its angle (at least one).
PipeSurface pipe_surface(const PipeSystem& pipe, int around = 32, double bend_step = 0.0873);

// Writes DIR/pipe.h5 (/points N x 3, /quads M x 4) and DIR/pipe.xdmf, each through a .part
// file renamed when complete. Throws std::runtime_error when a file cannot be written.
void write_pipe_surface(const PipeSurface& surface, const std::string& dir);

} // namespace elbow
