// SPDX-License-Identifier: MIT
// State of the pressure Poisson solver: the multigrid hierarchy, the Krylov vectors and
// the warm start (systems/gas/gas_pressure.cpp).
#pragma once
#include "components/fields.hpp"
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace elbow {

// One multigrid level of the pressure Poisson operator A x = b (7-point, symmetric).
struct PoissonLevel {
  std::size_t n = 0;
  std::array<std::vector<std::int32_t>, 6> nb; // -1: no coupling
  std::array<std::vector<double>, 6> w;        // off-diagonal weights (A_ij = -w)
  std::vector<double> diag;
  std::vector<double> inv_diag;
  // Coarsening: parent of each cell on the next coarser level; children of each coarse
  // cell in CSR form (fixed order -> deterministic restriction).
  std::vector<std::int32_t> parent;
  std::vector<std::int32_t> child_start, child;
  std::vector<double> x, b, r; // V-cycle work vectors
  std::array<int, 3> dims{0, 0, 0};
};

struct PressureSolverState {
  std::vector<PoissonLevel> levels;
  std::vector<double> coarse_factor; // dense Cholesky factor of the coarsest level
  bool singular = false;             // no Dirichlet face (periodic): zero-mean system
  std::vector<double> x, r, z, d, q; // PCG vectors (scaled pressure x = p dt h / rho)
  std::vector<double> rhs;
  static constexpr std::string_view component_name = "PressureSolverState";
  static constexpr Persistence persistence = Persistence::derived;
};

} // namespace elbow
