// SPDX-License-Identifier: MIT
// The static gas grid (structure of arrays): the sparse staggered (MAC) grid built once
// from the analytic pipe geometry (systems/gas/gas_grid.cpp). The fields on it are in
// components/gas_fields.hpp. No behaviour lives here.
//
// Storage convention. Only cells in or cut by the pipe are stored, plus one layer of
// ghost cells beyond the inlet and outlet planes. Cell c owns the three faces on its
// minus sides: the x-velocity of cell c lives on the face between c and its -x
// neighbour, and so on. Pressure, turbulent viscosity, eps_g and the momentum sink S
// are cell-centred. Fluid cells (the pressure unknowns) come first: [0, n_fluid); ghost
// cells follow.
#pragma once
#include "components/fields.hpp"
#include "components/vec3.hpp"
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace elbow {

enum class FluidCellKind : std::uint8_t { fluid = 0, inlet_ghost = 1, outlet_ghost = 2 };

// What a (minus) face is, for the projection and the boundary conditions.
enum class FaceKind : std::uint8_t {
  closed = 0,   // no open area (solid, or the neighbour is not stored): u = 0
  interior = 1, // between two fluid cells, open fraction > 0: projected
  inlet = 2,    // on the inlet plane: prescribed velocity
  outlet = 3,   // on the outlet plane (fluid | outlet ghost): projected, p = 0 beyond
  ghost = 4,    // owned by a ghost cell, off the end planes: set by the boundary system
};

// Neighbour directions: 0 -x, 1 +x, 2 -y, 3 +y, 4 -z, 5 +z. Direction 2a is -axis a.
inline constexpr int dir_minus(int axis) {
  return 2 * axis;
}
inline constexpr int dir_plus(int axis) {
  return 2 * axis + 1;
}

// Near-wall data of one momentum unknown (one face velocity): for each of the six
// directions, the distance to the wall along that direction in cell sizes (theta in
// (0,1]; 0 means "no wall that way"), the wall-normal components and the normal wall
// distance at the face centre.
struct WallLinks {
  std::vector<std::int32_t> cell;          // owner cell of the face
  std::vector<std::uint8_t> axis;          // velocity component / face axis
  std::array<std::vector<float>, 6> theta; // 0: regular neighbour that way
  std::vector<double> normal_distance;     // m, > 0
  Vec3Array normal;                        // unit wall normal, into the fluid
  std::size_t size() const { return cell.size(); }
};

// Options of the grid builder beyond the cell size.
struct FluidGridOptions {
  double cell_size = 0.005;
  // Straight single-leg pipe only: wrap along the leg's grid axis (no inlet / outlet).
  bool periodic = false;
  // Put the inlet axis through cell centres (default: through cell faces / corners,
  // which also aligns the outlet plane of the standard bends with a grid plane).
  bool axis_through_cell_centres = false;
};

// Which face momentum equations receive a cell's momentum source (docs/gas.md, "Momentum
// sources on faces"), per axis a, as a gather list per face: the a-face owned by cell f
// receives sum_k weight[k] S_a[cell[k]] per unit volume (k in [offset[f], offset[f+1])),
// weight = phi_q / (number of active a-faces of q) for the two a-faces of cell q, so
// sum_f h^3 s_f = sum_q V_q S_q exactly. A cell with no active a-face (a sliver) gives its
// share to the fullest nearby cell that has one (up to two cells away); `unreachable`
// counts the fluid cells that have none in reach.
struct FaceSourceMap {
  std::array<std::vector<std::uint32_t>, 3> offset; // n_cells + 1 per axis
  std::array<std::vector<std::int32_t>, 3> cell;
  std::array<std::vector<double>, 3> weight;
  std::array<std::size_t, 3> redirected{0, 0, 0};  // sliver cells whose share moved
  std::array<std::size_t, 3> unreachable{0, 0, 0}; // fluid cells none of whose share lands
};

// Static grid: geometry, topology, face fractions, wall data. Built once per scene by
// build_fluid_grid() from the shared PipeSystem.
struct FluidGrid {
  double h = 0;         // cell size, m
  Vec3 origin{0, 0, 0}; // corner of dense cell (0,0,0)
  std::array<int, 3> dims{0, 0, 0};
  int periodic_axis = -1;          // -1: none; else the straight pipe wraps along that axis
  double pipe_radius = 0;          // m
  std::vector<std::int32_t> dense; // dense (i + nx (j + ny k)) -> cell index, -1 absent

  std::size_t n_fluid = 0;                     // pressure unknowns: cells [0, n_fluid)
  std::size_t n_cells = 0;                     // fluid + ghost cells
  std::vector<std::int32_t> ci, cj, ck;        // dense index of each cell
  std::vector<std::uint8_t> kind;              // FluidCellKind
  std::array<std::vector<std::int32_t>, 6> nb; // neighbour cell, -1 when not stored

  // Per cell, per axis a: the minus face of the cell normal to a.
  std::array<std::vector<double>, 3> open;       // open area fraction in [0,1]
  std::array<std::vector<std::uint8_t>, 3> face; // FaceKind
  std::array<std::vector<double>, 3> face_phi;   // signed wall distance at face centre (<0 fluid)
  // Momentum unknown flag: face is interior/outlet and its centre lies in the fluid.
  std::array<std::vector<std::uint8_t>, 3> active;
  // The face carries a fluid velocity usable as a stencil neighbour: open (any kind but
  // closed) and its centre in the fluid. Convection extrapolates across the others.
  std::array<std::vector<std::uint8_t>, 3> usable;
  // Index into `walls` for faces with a wall within one cell in some direction, else -1.
  std::array<std::vector<std::int32_t>, 3> wall_link;
  WallLinks walls;

  std::vector<double> wall_distance;   // cell centre distance to the wall, m (> 0 inside)
  std::vector<double> volume_fraction; // fluid fraction of the cell volume
  // Wall cells: centre within one cell size of the wall (or outside the fluid), whatever
  // their face fractions; they get the wall treatment of the turbulence (docs/gas.md).
  std::vector<std::uint8_t> near_wall;
  FaceSourceMap source_map; // cell momentum sources -> face momentum equations

  // Boundary faces: owner cell and axis; sign = +1 when the inflow / outflow direction is
  // +axis.
  std::vector<std::int32_t> inlet_cell, outlet_cell;
  std::vector<std::uint8_t> inlet_axis_of, outlet_axis_of;
  int inlet_axis = 0, outlet_axis = 0; // grid axis of the inlet / outlet normal
  int inlet_sign = 1, outlet_sign = 1; // inflow along +axis (1) or -axis (-1)
  Vec3 inlet_point{0, 0, 0}, outlet_point{0, 0, 0};
  // Ghost cells: the fluid cell they copy from (outlet) or face (inlet).
  std::vector<std::int32_t> ghost_source; // size n_cells - n_fluid

  double inlet_area = 0;  // discrete open area of the inlet plane, m^2
  double outlet_area = 0; // same for the outlet
  double fluid_volume = 0;

  std::size_t size() const { return n_cells; }
  static constexpr std::string_view component_name = "FluidGrid";
  static constexpr Persistence persistence = Persistence::scene;
};

// Centre of stored cell c (ghosts included: their lattice index lies outside the box).
inline Vec3 cell_centre(const FluidGrid& g, std::size_t c) {
  return {g.origin[0] + (g.ci[c] + 0.5) * g.h, g.origin[1] + (g.cj[c] + 0.5) * g.h,
          g.origin[2] + (g.ck[c] + 0.5) * g.h};
}

} // namespace elbow
