// SPDX-License-Identifier: MIT
// The pipe's wall surface for ParaView: quadrilaterals on the analytic geometry
// (components/pipe_geometry.hpp), legs and bends, written as DIR/pipe.h5 + DIR/pipe.xdmf so
// that particles and gas can be seen inside their pipe.
#pragma once
#include "components/pipe_geometry.hpp"
#include "components/pipe_wall_cells.hpp"
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace elbow {

struct PipeSurface {
  std::vector<Vec3> points;                       // every point lies on the wall
  std::vector<std::array<std::int64_t, 4>> quads; // point indices; right-handed normal points out
};

// One quadrilateral per wall cell (components/pipe_wall_cells.hpp), in cell order, on the
// rings of the cells: cell data written beside it lines up with the quads.
PipeSurface pipe_surface(const PipeSystem& pipe, const PipeWallCells& cells);

// Data on the quads (one value, or `width` values, per quad, in quad order): /cells/NAME in
// pipe.h5; the one-value fields also as cell attributes in pipe.xdmf.
struct SurfaceCellField {
  std::string name;
  std::vector<double> values;
  std::size_t width = 1;
};

// Writes DIR/pipe.h5 (/points N x 3, /quads M x 4, /cells/...) and DIR/pipe.xdmf, each
// through a .part file renamed when complete. Throws InputError when a file cannot be
// written.
// `cell_attributes`: numbers written as attributes of /cells (what a reader of the cell data
// needs to place it, e.g. the bends' arc lengths).
using SurfaceAttributes = std::vector<std::pair<std::string, std::vector<double>>>;
void write_pipe_surface(const PipeSurface& surface, const std::string& dir,
                        const std::vector<SurfaceCellField>& cell_data = {},
                        const SurfaceAttributes& cell_attributes = {});

} // namespace elbow
