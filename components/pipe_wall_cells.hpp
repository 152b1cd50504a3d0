// SPDX-License-Identifier: MIT
// The pipe wall cut into cells for wall statistics (docs/outputs.md, "Wall wear"): rings
// along the centreline, each band between two rings cut into `around` cells round the pipe.
// The angle round the pipe is measured in a frame carried along the centreline without
// twist (parallel transport), so that one description serves the surface mesh of pipe.xdmf,
// the mapping of a wall point to its cell and the areas. Derived from the analytic pipe
// (components/pipe_geometry.hpp); constant in a run.
#pragma once
#include "components/fields.hpp"
#include "components/pipe_geometry.hpp"
#include <cstddef>
#include <vector>

namespace elbow {

struct PipeWallCells {
  int around = 0;                // cells round the pipe
  std::vector<double> ring_s;    // arc length of each ring, from 0 to the pipe's total length
  std::vector<int> ring_segment; // the piece each band (ring k to k + 1) lies on
  std::vector<Vec3> segment_u;   // the frame's u at the start of each piece (v = tangent x u)
  std::vector<double> area;      // m^2, per cell (band-major: band * around + j)
  std::size_t bands() const { return ring_s.empty() ? 0 : ring_s.size() - 1; }
  std::size_t cells() const { return bands() * std::size_t(around); }
  static constexpr std::string_view component_name = "PipeWallCells";
  static constexpr Persistence persistence = Persistence::scene;
};

// Rings at every piece's ends, legs cut into bands of at most `leg_step` m, bends into bands
// of at most `bend_step` rad; `around` cells round the pipe, the first bend's outer wall at
// the centre of a cell.
PipeWallCells pipe_wall_cells(const PipeSystem& pipe, int around = 32, double leg_step = 0.025,
                              double bend_step = 0.0873);

// The transported frame at arc length s (clamped to the pipe): centreline point, tangent and
// the unit vectors u, v = tangent x u that the angle round the pipe is measured in.
struct WallFrame {
  Vec3 point, tangent, u, v;
};
WallFrame wall_frame_at(const PipeSystem& pipe, const PipeWallCells& cells, double s);

// The wall point at arc length s and angle theta round the pipe (rad, from u towards v).
Vec3 wall_point_at(const PipeSystem& pipe, const PipeWallCells& cells, double s, double theta);

// Cell of the wall point of a query (pipe_wall_query), -1 past the open ends.
std::ptrdiff_t wall_cell_of(const PipeSystem& pipe, const PipeWallCells& cells,
                            const PipeWallPoint& w);

// For a band on a bend: the angle round the pipe (rad) of the bend's outer wall, where the
// centreline's curvature points away from. Every cell's position round the pipe is reported
// from the outer wall of the nearest bend (the band's own, else the one before, else the one
// after); NaN in a pipe without bends.
double outer_wall_angle(const PipeSystem& pipe, const PipeWallCells& cells, std::size_t band);

} // namespace elbow
