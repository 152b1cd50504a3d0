// SPDX-License-Identifier: MIT
// The wall-wear outputs (docs/outputs.md, "Wall wear"): per-cell data for pipe.h5/pipe.xdmf
// and the summary's `wear` section with each erosion model's hotspot.
#pragma once
#include "components/pipe_wall_cells.hpp"
#include "components/wall_wear.hpp"
#include "engine/io/pipe_surface.hpp"
#include <nlohmann/json.hpp>
#include <vector>

namespace elbow {

// Per cell over the counting window of `window` s: impacts, impact rate per m^2 and s, mean
// normal and tangential impact speed, mean impact angle, impact energy flux, each model's
// erosion depth rate, the cell's place (arc length, angle from the outer wall) and area; and
// the angle histogram (WallWear::angle_bins columns).
std::vector<SurfaceCellField> wear_cell_fields(const PipeSystem& pipe, const PipeWallCells& cells,
                                               const WallWear& wear, double window);

// The attributes of /cells that place the data: diameter (m), window (s, start and end),
// around (cells round the pipe), rings (their arc lengths, m: band k lies between rings k and
// k + 1) and bends (each bend's start and end arc length, m, in pipe order).
SurfaceAttributes wear_cell_attributes(const PipeSystem& pipe, const PipeWallCells& cells,
                                       double start, double end);

// Writes DIR/wear_map.png with scripts/plot_wear.py (pipe.h5 must hold the wear data); false,
// with a note on stderr, if it cannot.
bool plot_wear(const std::string& dir, const std::string& title);

// Where a wall cell is: on which piece, how far along it and round the pipe.
struct WallCellPlace {
  int segment = -1;
  bool bend = false;
  double along = 0;      // bend: degrees from its start; leg: m from its start
  double around_deg = 0; // degrees from the outer wall of the nearest bend (NaN without bends)
  double s = 0;          // m, arc length of the cell centre from the inlet
};
WallCellPlace wall_cell_place(const PipeSystem& pipe, const PipeWallCells& cells, std::size_t cell);

// The summary's `wear` section: counts, the window, and per model the total removal rate and
// the hotspot (the cell of the largest depth rate) with its place.
nlohmann::json wear_json(const PipeSystem& pipe, const PipeWallCells& cells, const WallWear& wear,
                         const WearSettings& settings, double end_time);

} // namespace elbow
