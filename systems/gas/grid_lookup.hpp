// SPDX-License-Identifier: MIT
// Lattice lookups on the gas grid (components/fluid_grid.hpp): a lattice index along one
// axis (wrapped on the periodic axis, -1 off the grid) and the stored cell at (i, j, k). One
// definition for every interpolant (the particles' face interpolation, the wall model's
// cell-centre one).
#pragma once
#include "components/fluid_grid.hpp"
#include <cstddef>
#include <cstdint>

namespace elbow::grid_lookup {

inline int lattice_index(const FluidGrid& g, int axis, int i) {
  if (axis == g.periodic_axis) return (i % g.dims[axis] + g.dims[axis]) % g.dims[axis];
  return i >= 0 && i < g.dims[axis] ? i : -1;
}

// The dense entry at lattice indices that lattice_index accepted: a stored cell's index, or
// < 0 where the lattice has none.
inline std::int32_t cell_at(const FluidGrid& g, int i, int j, int k) {
  return g.dense[std::size_t(i) +
                 std::size_t(g.dims[0]) * (std::size_t(j) + std::size_t(g.dims[1]) * k)];
}

} // namespace elbow::grid_lookup
