// SPDX-License-Identifier: MIT
// Builds the sparse cut-cell MAC grid of the pipe from the shared analytic geometry.
#pragma once
#include "components/fluid_grid.hpp"
#include "components/pipe_geometry.hpp"

namespace elbow {

// Throws std::invalid_argument if the inlet / outlet axes are not grid axes or the end
// legs are not straight (the grid is aligned with them).
FluidGrid build_fluid_grid(const PipeSystem& pipe, const FluidGridOptions& options);

// Fills grid.source_map from the active faces and volume fractions (called by
// build_fluid_grid; systems/gas/face_source_map.cpp).
void build_face_source_map(FluidGrid& grid);

} // namespace elbow
