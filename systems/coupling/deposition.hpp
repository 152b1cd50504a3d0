// SPDX-License-Identifier: MIT
// Deposition of particle quantities onto the gas cells with the coupling kernel
// (docs/coupling.md): the solids volume into eps_g, a per-particle force into the
// momentum sink S. Fixed-order sums (components/coupling_stencils.hpp): 1 and N threads
// give bitwise-identical fields. Pure functions of the static grid and plain arrays.
#pragma once
#include "components/coupling_stencils.hpp"
#include "components/fluid_grid.hpp"
#include "components/vec3.hpp"
#include <cstdint>
#include <vector>

namespace elbow {

// What a deposition pass did: how many groups it ran concurrently and on how many distinct
// threads (1 on the serial path), so a test can tell that the parallel path ran.
struct DepositionReport {
  std::size_t concurrent_groups = 0;
  std::size_t threads = 0;
};

// Kernel stencils of every particle at `position` (cells [0, n_fluid) with phi > 0 only;
// a periodic axis wraps). A particle whose kernel touches no fluid cell gets an empty
// stencil and is counted in `unresolved`.
void build_cell_stencils(const FluidGrid& grid, const Vec3Array& position, CellStencils& stencils);

struct GasFractionReport {
  std::uint64_t clamped = 0; // fluid cells raised to the floor
  double min_unclamped = 1;  // smallest 1 - eps_s before clamping
  DepositionReport deposition;
};

// eps_g = max(1 - eps_s, floor) on the fluid cells [0, n_fluid), with the solids fraction
// eps_s,c = sum_p V_p W_pc / V_c, V_p = 4/3 pi r_p^3. Ghost cells are left to the gas
// boundary system. Without clamps, sum_c V_c (1 - eps_g,c) = sum_p V_p to round-off.
GasFractionReport gas_volume_fraction(const FluidGrid& grid, const CellStencils& stencils,
                                      const std::vector<double>& radius, double floor,
                                      std::vector<double>& eps_g);

// S_c += scale sum_p f_p W_pc / V_c (N/m^3; `S` sized to the grid's cells). With f_p the gas
// force on particle p and scale = 1 / (sub-steps), accumulated over the DEM sub-steps, S is
// their mean and sum_c V_c S_c = sum_p f_p: the gas, whose equations carry -S, receives
// minus the force on the particles.
DepositionReport deposit_force(const CellStencils& stencils, const Vec3Array& force, double scale,
                               Vec3Array& S);

// The same for a force and a scalar coefficient in one pass: S_c += scale sum_p f_p W_pc / V_c
// and B_c += scale sum_p beta_p W_pc / V_c (the drag coefficient per unit volume).
DepositionReport deposit_force_and_coefficient(const CellStencils& stencils, const Vec3Array& force,
                                               const std::vector<double>& beta, double scale,
                                               Vec3Array& S, std::vector<double>& B);

// One particle's stencil at x (27 entries, packed, -1 after the last), as
// build_cell_stencils makes it; false when the kernel touches no fluid cell.
bool cell_stencil(const FluidGrid& grid, const Vec3& x, std::int32_t* cell, double* weight);

} // namespace elbow
