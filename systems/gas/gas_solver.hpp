// SPDX-License-Identifier: MIT
// Gas phase: incompressible, turbulent (mixing-length RANS) flow on the sparse cut-cell
// MAC grid of components/fluid_cells.hpp. Projection method, one gas step =
//   gas_boundary_conditions -> gas_turbulence -> gas_momentum_predictor
//   -> gas_pressure_solve -> gas_velocity_correction -> gas_boundary_conditions
// (gas_step() runs this sequence; the scheduler may call the systems itself).
// See docs/gas.md for the model and its validation.
#pragma once
#include "components/fluid_cells.hpp"
#include "components/pipe_geometry.hpp"
#include <optional>
#include <string>
#include <string_view>

namespace elbow {

enum class GasModel { simplified, traditional };       // DESIGN §3
enum class TurbulenceModel { laminar, mixing_length }; // laminar: molecular viscosity only
enum class InletProfile { uniform, developed };        // developed: 1/7 power law

struct GasSolverSettings {
  GasModel model = GasModel::simplified;
  double density = 1.225;       // kg/m^3
  double viscosity = 1.8e-5;    // dynamic, Pa s
  double inlet_velocity = 11.9; // bulk inlet velocity, m/s
  double dt = 5e-4;             // gas time step, s
  double cell_size = 0.005;     // m
  TurbulenceModel turbulence = TurbulenceModel::mixing_length;
  InletProfile inlet_profile = InletProfile::uniform;
  double tolerance = 1e-4;      // Poisson: max |div u| h / U_ref per cell
  int max_iterations = 200;     // Poisson PCG iterations
  int min_iterations = 1;       // at least this many, so p follows the flow every step
  double max_substep_cfl = 0.9; // convective sub-step CFL limit of each 1D sweep
  Vec3 gravity{0, 0, 0};        // m/s^2 (the scene passes its gravity)
  double reference_velocity() const { return inlet_velocity > 0 ? inlet_velocity : 1.0; }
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

// What one gas step did (all per step; the profiler records them).
struct GasStepReport {
  int poisson_iterations = 0;
  double poisson_residual = 0; // final max |div| h / U_ref
  double max_cfl = 0;          // max over faces of |u_d| dt / h (per direction)
  double max_cfl_sum = 0;      // max over faces of sum_d |u_d| dt / h
  int convective_substeps = 0; // largest per-direction sub-step count
  int convective_passes = 0;   // 1D convective sweeps in all
  int diffusive_substeps = 0;
  double inlet_flux = 0;     // gas volume flow in (eps-weighted), m^3/s
  double outlet_flux = 0;    // gas volume flow out, m^3/s
  double max_divergence = 0; // after correction, max |div| h / U_ref
  // wall time of each system in this step, s
  double t_boundary = 0, t_turbulence = 0, t_predictor = 0, t_pressure = 0, t_correction = 0;
};

// --- setup ------------------------------------------------------------------------

// Builds the sparse cut-cell grid of the pipe from the shared geometry. Throws
// std::invalid_argument if the inlet / outlet axes are not grid axes or the end legs are
// not straight (the grid is aligned with them).
FluidGrid build_fluid_grid(const PipeSystem& pipe, const FluidGridOptions& options);

// Sizes the fields for the grid and sets the initial state: eps_g = 1, S = 0, u = inlet
// profile along the pipe axis in straight legs (zero elsewhere), p = 0.
void init_fluid_cells(const FluidGrid& grid, const GasSolverSettings& settings, FluidCells& cells);

// Builds the multigrid hierarchy (structure and eps-independent weights).
void init_pressure_solver(const FluidGrid& grid, PressureSolverState& state);

// --- systems (one gas step) ---------------------------------------------------------

// Inlet face velocities (uniform or developed profile), ghost-cell values (inlet:
// inflow; outlet: zero gradient), eps_g of the ghosts.
void gas_boundary_conditions(const FluidGrid& grid, const GasSolverSettings& settings,
                             FluidCells& cells);

// Cell-centre velocity, friction velocity and mixing-length turbulent viscosity.
void gas_turbulence(const FluidGrid& grid, const GasSolverSettings& settings, const Vec3Array& u,
                    Vec3Array& uc, std::vector<double>& u_tau, std::vector<double>& nu_t);

struct PredictorReport {
  double max_cfl = 0, max_cfl_sum = 0;
  int convective_substeps = 0; // largest number of sub-steps of one direction
  int convective_passes = 0;   // 1D sweeps in all (sum over the three directions)
  int diffusive_substeps = 0;
};

// u* = u + dt (-(u.grad)u + (1/eps) div(eps nu_eff grad u) + g - S/(eps rho)), with
// bounded second-order convection (split 1D flux-limited Lax-Wendroff sweeps, van Leer
// limiter, each sub-stepped to max_substep_cfl) and
// cut-cell no-slip walls (laminar model: Shortley-Weller at the exact wall crossing;
// mixing-length model: finite-volume wall stress from the law of the wall).
PredictorReport gas_momentum_predictor(const FluidGrid& grid, const GasSolverSettings& settings,
                                       const FluidCells& cells, GasWorkspace& work);

struct PressureReport {
  int iterations = 0;
  double residual = 0; // max |div| h / U_ref
};

// Solves the weighted Poisson equation for the pressure that makes u* divergence free
// through the open face areas (traditional model: face weights times face eps_g, with
// the d eps/dt term). MG-preconditioned CG, warm-started from the previous pressure.
PressureReport gas_pressure_solve(const FluidGrid& grid, const GasSolverSettings& settings,
                                  const std::vector<double>& eps_g,
                                  const std::vector<double>& eps_g_prev, const Vec3Array& u_star,
                                  PressureSolverState& state, std::vector<double>& p);

// u = u* - dt/rho grad p on every open interior and outlet face.
void gas_velocity_correction(const FluidGrid& grid, const GasSolverSettings& settings,
                             const std::vector<double>& p, const Vec3Array& u_star, Vec3Array& u);

// --- diagnostics ----------------------------------------------------------------------

struct FluxReport {
  double inlet = 0, outlet = 0; // eps-weighted volume flows, m^3/s
  double max_divergence = 0;    // max over fluid cells |div| h / U_ref (traditional:
                                // includes the d eps/dt term)
};
FluxReport gas_fluxes(const FluidGrid& grid, const GasSolverSettings& settings,
                      const FluidCells& cells);

// Area-weighted mean pressure of the fluid cells on the inlet plane, Pa. The outlet is at
// p = 0, so this is the pressure drop of the pipe system (gravity included if set).
double gas_inlet_pressure(const FluidGrid& grid, const FluidCells& cells);

// Volume flow through the plane x_axis = coordinate (a grid face plane nearest to it).
double gas_plane_flux(const FluidGrid& grid, const FluidCells& cells, int axis, double coordinate);

// Velocity at a point (trilinear on the staggered components, closed faces count as 0).
Vec3 gas_sample_velocity(const FluidGrid& grid, const FluidCells& cells, const Vec3& x);
// Pressure at the cell containing x (nearest cell value), Pa; NaN outside the grid.
double gas_sample_pressure(const FluidGrid& grid, const FluidCells& cells, const Vec3& x);

// --- one gas step ---------------------------------------------------------------------

// Runs the systems above in order and returns the step report (with per-system times).
// Traditional model: the coupling writes the new eps_g into cells.eps_g before the step;
// the step uses (eps_g - eps_g_prev)/dt and then copies eps_g into eps_g_prev.
GasStepReport gas_step(const FluidGrid& grid, const GasSolverSettings& settings, FluidCells& cells,
                       GasWorkspace& work, PressureSolverState& pressure);

// Everything the engine needs for a gas phase, built from the pipe and the settings.
struct GasPhase {
  FluidGrid grid;
  FluidCells cells;
  GasWorkspace work;
  PressureSolverState pressure;
};
GasPhase make_gas_phase(const PipeSystem& pipe, const GasSolverSettings& settings);

std::string to_string(GasModel m);
std::string to_string(TurbulenceModel m);
std::string to_string(InletProfile m);
// Scene-key values ("simplified" | "traditional", "mixing_length" | "laminar",
// "uniform" | "developed"); nullopt for anything else (the scene loader reports it).
std::optional<GasModel> gas_model_from_string(std::string_view s);
std::optional<TurbulenceModel> turbulence_model_from_string(std::string_view s);
std::optional<InletProfile> inlet_profile_from_string(std::string_view s);

} // namespace elbow
