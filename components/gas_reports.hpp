// SPDX-License-Identifier: MIT
// What the gas systems report about each step (one component per system, so reporting
// adds no false dependencies), and the run-long monitor that gas_monitor_update fills.
#pragma once
#include "components/vec3.hpp"
#include <cstdint>
#include <vector>

namespace elbow {

// The limiters of the gas model, each named and counted (cells or faces per step where it
// bound). docs/gas.md says why each exists.
struct GasLimiterCounts {
  std::uint64_t nu_t_cap = 0;            // nu_t clipped at 0.1 U_ref R (cells)
  std::uint64_t wall_distance_floor = 0; // wall-cell distance raised to 0.05 h (cells)
  std::uint64_t log_law_floor = 0;       // E y+ raised to 1.01 in the log law (faces, cells)
  GasLimiterCounts& operator+=(const GasLimiterCounts& o) {
    nu_t_cap += o.nu_t_cap;
    wall_distance_floor += o.wall_distance_floor;
    log_law_floor += o.log_law_floor;
    return *this;
  }
};

struct GasTurbulenceReport {
  GasLimiterCounts limiters;
};

struct GasConvectionReport {
  double max_cfl = 0;          // max over faces of |u_d| dt / h (per direction)
  double max_cfl_sum = 0;      // max over faces of sum_d |u_d| dt / h
  int convective_substeps = 0; // largest per-direction sub-step count
  int convective_passes = 0;   // 1D sweeps in all (sum over the three directions)
};

struct GasDiffusionReport {
  int diffusive_substeps = 0;
  GasLimiterCounts limiters;
};

struct GasPressureReport {
  int iterations = 0;
  double residual = 0; // final max |div| h / U_ref
};

struct GasFluxReport {
  double inlet = 0, outlet = 0; // eps-weighted volume flows, m^3/s
  double storage = 0;           // traditional: sum_c V_c d eps_g/dt, m^3/s (in = out + this)
  double max_divergence = 0;    // max over fluid cells |div| h / U_ref (with d eps/dt)
};

// One gas step, assembled from the reports above.
struct GasStepReport {
  int poisson_iterations = 0;
  double poisson_residual = 0;
  double max_cfl = 0, max_cfl_sum = 0;
  int convective_substeps = 0, convective_passes = 0, diffusive_substeps = 0;
  double inlet_flux = 0, outlet_flux = 0, max_divergence = 0;
  GasLimiterCounts limiters;
};

// Per-run gas diagnostics, kept for summary.json and the stability report.
struct GasMonitor {
  std::uint64_t steps = 0;
  GasStepReport last;
  std::uint64_t poisson_iterations = 0; // sum over steps
  int max_poisson_iterations = 0;
  double max_poisson_residual = 0;
  double max_cfl = 0; // over all steps (per-direction CFL)
  int max_convective_substeps = 0;
  double max_mass_imbalance = 0; // max over steps |Q_out - Q_in| / Q_in
  double max_divergence = 0;
  std::uint64_t non_finite = 0; // steps with NaN/Inf velocity
  GasLimiterCounts limiters;    // summed over steps
  // Pressure drop history between the two stations below (one entry per step).
  bool has_stations = false;
  Vec3 upstream_point{0, 0, 0}, downstream_point{0, 0, 0};
  double station_distance = 0; // centreline distance between them, m
  std::vector<double> time, pressure_drop, inlet_flux, outlet_flux;
  // Coupled runs, per gas step that took a particle reaction: the interval it came from and
  // what the face momentum equations received of it (GasFaceForcing::received), N.
  std::vector<double> exchange_interval_end;
  std::vector<Vec3> exchange_received;
};

} // namespace elbow
