// SPDX-License-Identifier: MIT
// What the gas systems report about each step (one component per system, so reporting
// adds no false dependencies), and the run-long monitor that gas_monitor_update fills.
#pragma once
#include "components/fields.hpp"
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
  std::uint64_t k_floor = 0;             // k-epsilon: k raised to its floor (cells)
  std::uint64_t epsilon_floor = 0;       // k-epsilon: epsilon raised to its floor (cells)
  GasLimiterCounts& operator+=(const GasLimiterCounts& o) {
    nu_t_cap += o.nu_t_cap;
    wall_distance_floor += o.wall_distance_floor;
    log_law_floor += o.log_law_floor;
    k_floor += o.k_floor;
    epsilon_floor += o.epsilon_floor;
    return *this;
  }
  static constexpr auto fields() {
    return std::tuple{field("nu_t_cap", &GasLimiterCounts::nu_t_cap),
                      field("wall_distance_floor", &GasLimiterCounts::wall_distance_floor),
                      field("log_law_floor", &GasLimiterCounts::log_law_floor),
                      field("k_floor", &GasLimiterCounts::k_floor),
                      field("epsilon_floor", &GasLimiterCounts::epsilon_floor)};
  }
};

struct GasTurbulenceReport {
  GasLimiterCounts limiters;
  static constexpr std::string_view component_name = "GasTurbulenceReport";
  static constexpr Persistence persistence = Persistence::derived;
};

// k-epsilon transport (docs/gas.md, "k-epsilon"): the floors the two equations applied.
struct GasTransportReport {
  GasLimiterCounts limiters;
  static constexpr std::string_view component_name = "GasTransportReport";
  static constexpr Persistence persistence = Persistence::derived;
};

struct GasConvectionReport {
  double max_cfl = 0;          // max over faces of |u_d| dt / h (per direction)
  double max_cfl_sum = 0;      // max over faces of sum_d |u_d| dt / h
  int convective_substeps = 0; // largest per-direction sub-step count
  int convective_passes = 0;   // 1D sweeps in all (sum over the three directions)
  static constexpr std::string_view component_name = "GasConvectionReport";
  static constexpr Persistence persistence = Persistence::derived;
};

struct GasDiffusionReport {
  int diffusive_substeps = 0;
  GasLimiterCounts limiters;
  static constexpr std::string_view component_name = "GasDiffusionReport";
  static constexpr Persistence persistence = Persistence::derived;
};

struct GasPressureReport {
  int iterations = 0;
  double residual = 0; // final max |div| h / U_ref
  static constexpr std::string_view component_name = "GasPressureReport";
  static constexpr Persistence persistence = Persistence::derived;
};

struct GasFluxReport {
  double inlet = 0, outlet = 0; // eps-weighted volume flows, m^3/s
  double storage = 0;           // traditional: sum_c V_c d eps_g/dt, m^3/s (in = out + this)
  double max_divergence = 0;    // max over fluid cells |div| h / U_ref (with d eps/dt)
  static constexpr std::string_view component_name = "GasFluxReport";
  static constexpr Persistence persistence = Persistence::derived;
};

// One gas step, assembled from the reports above.
struct GasStepReport {
  int poisson_iterations = 0;
  double poisson_residual = 0;
  double max_cfl = 0, max_cfl_sum = 0;
  int convective_substeps = 0, convective_passes = 0, diffusive_substeps = 0;
  double inlet_flux = 0, outlet_flux = 0, max_divergence = 0;
  GasLimiterCounts limiters;
  static constexpr auto fields() {
    return std::tuple{field("poisson_iterations", &GasStepReport::poisson_iterations),
                      field("poisson_residual", &GasStepReport::poisson_residual),
                      field("max_cfl", &GasStepReport::max_cfl),
                      field("max_cfl_sum", &GasStepReport::max_cfl_sum),
                      field("convective_substeps", &GasStepReport::convective_substeps),
                      field("convective_passes", &GasStepReport::convective_passes),
                      field("diffusive_substeps", &GasStepReport::diffusive_substeps),
                      field("inlet_flux", &GasStepReport::inlet_flux),
                      field("outlet_flux", &GasStepReport::outlet_flux),
                      field("max_divergence", &GasStepReport::max_divergence),
                      field("limiters", &GasStepReport::limiters)};
  }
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
  static constexpr std::string_view component_name = "GasMonitor";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("steps", &GasMonitor::steps),
                      field("last", &GasMonitor::last),
                      field("poisson_iterations", &GasMonitor::poisson_iterations),
                      field("max_poisson_iterations", &GasMonitor::max_poisson_iterations),
                      field("max_poisson_residual", &GasMonitor::max_poisson_residual),
                      field("max_cfl", &GasMonitor::max_cfl),
                      field("max_convective_substeps", &GasMonitor::max_convective_substeps),
                      field("max_mass_imbalance", &GasMonitor::max_mass_imbalance),
                      field("max_divergence", &GasMonitor::max_divergence),
                      field("non_finite", &GasMonitor::non_finite),
                      field("limiters", &GasMonitor::limiters),
                      field("time", &GasMonitor::time),
                      field("pressure_drop", &GasMonitor::pressure_drop),
                      field("inlet_flux", &GasMonitor::inlet_flux),
                      field("outlet_flux", &GasMonitor::outlet_flux),
                      field("exchange_interval_end", &GasMonitor::exchange_interval_end),
                      field("exchange_received", &GasMonitor::exchange_received)};
  }
  // The restart check (engine/io/hdf5_archive.hpp): one history entry per gas step.
  static std::string restored_problem(const GasMonitor& m) {
    const std::size_t n = m.time.size();
    const bool same =
        m.pressure_drop.size() == n && m.inlet_flux.size() == n && m.outlet_flux.size() == n;
    return same ? "" : "histories of different lengths";
  }
};

} // namespace elbow
