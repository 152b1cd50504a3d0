// SPDX-License-Identifier: MIT
// Per-particle coupling-kernel stencils on the gas cell centres (docs/coupling.md),
// rebuilt from the particle positions by build_cell_stencils. Plain data.
#pragma once
#include "components/fields.hpp"
#include <cstddef>
#include <cstdint>
#include <vector>

namespace elbow {

// Entries [27 p, 27 p + 27) belong to particle slot p: the fluid cells its kernel touches
// (packed from the front, -1 after the last) and the deposition weight W_pc / V_c in 1/m^3,
// W_pc = w_c phi_c / sum_c' w_c' phi_c' (normalised over the fluid part of the cells it
// touches: sum_c W_pc = 1), V_c = phi_c h^3 the cell's fluid volume. A quantity q_p
// deposits as a density q_p W_pc / V_c, so sum_c V_c (density)_c = q_p exactly.
//
// Fixed-order parallel deposition: particles are grouped by slabs of `slab_planes` grid
// planes across the grid's longest axis. Group s < slabs holds the particles whose kernel
// lies inside slab s; group slabs + s those that reach from slab s into s + 1; the last
// group those that wrap around a periodic axis. Inside a group, slot order. The slab
// groups run concurrently, then the even boundary groups, then the odd ones, then the
// wrapping group: no two concurrent groups touch one cell, and every cell receives its
// contributions in the same order for any number of threads.
struct CellStencils {
  static constexpr std::size_t width = 27;
  static constexpr int slab_planes = 8;
  std::vector<std::int32_t> cell;
  std::vector<double> weight; // 1/m^3
  int slab_axis = 0;
  std::size_t slabs = 0;
  std::vector<std::uint32_t> group_start; // CSR over groups: 2 slabs + 1 groups
  std::vector<std::uint32_t> members;     // particle slots, group by group
  bool parallel = false;                  // the last build had >= serial_below particles
  std::uint64_t unresolved = 0;           // particles of the last build touching no fluid cell
  std::size_t serial_below = 8192;        // particles: fewer are handled serially
  std::size_t size() const { return cell.size() / width; }
  static constexpr std::string_view component_name = "CellStencils";
  static constexpr Persistence persistence = Persistence::derived;
};

} // namespace elbow
