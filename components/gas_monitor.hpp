// SPDX-License-Identifier: MIT
// Per-step diagnostics of the gas phase (filled by systems/gas/gas_systems.cpp).
#pragma once
#include "components/vec3.hpp"
#include "systems/gas/gas_solver.hpp"
#include <cstdint>
#include <vector>

namespace elbow {

// Per-step gas diagnostics, kept for summary.json and the stability report.
struct GasMonitor {
  std::uint64_t steps = 0;
  GasStepReport last;
  std::uint64_t poisson_iterations = 0; // sum over steps
  int max_poisson_iterations = 0;
  double max_poisson_residual = 0;
  double max_cfl = 0;                  // over all steps (per-direction CFL)
  int max_convective_substeps = 0;
  double max_mass_imbalance = 0;       // max over steps |Q_out - Q_in| / Q_in
  double max_divergence = 0;
  std::uint64_t non_finite = 0;        // steps with NaN/Inf velocity
  // Pressure drop history between the two stations below (one entry per step).
  Vec3 upstream_point{0, 0, 0}, downstream_point{0, 0, 0};
  double station_distance = 0;         // centreline distance between them, m
  std::vector<double> time, pressure_drop, inlet_flux, outlet_flux;
};

} // namespace elbow
