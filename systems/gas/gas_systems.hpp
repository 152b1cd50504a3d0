// SPDX-License-Identifier: MIT
// Gas phase: incompressible, turbulent (mixing-length RANS) flow on the sparse cut-cell
// MAC grid (components/fluid_grid.hpp), by a projection method. Each function below is a
// system of the gas stage (engine/core/gas_stage.cpp builds the stage, in this order): it takes
// the components it reads as const& and those it writes as &, so the task graph is read
// off the signatures. See docs/gas.md for the model and its validation.
#pragma once
#include "components/fluid_grid.hpp"
#include "components/gas_fields.hpp"
#include "components/gas_reports.hpp"
#include "components/gas_settings.hpp"
#include "components/pressure_solver.hpp"
#include "components/settings.hpp"

namespace elbow {

// --- setup ----------------------------------------------------------------------------

// Sizes the fields for the grid: u = 0, p = 0, eps_g = 1, S = 0.
void init_gas_fields(const FluidGrid& grid, GasVelocity& velocity, GasCellVelocity& centre,
                     GasPressure& pressure, GasTurbulence& turbulence,
                     GasVolumeFraction& volume_fraction, GasMomentumSource& source,
                     GasFaceViscosity& face_viscosity, GasFaceForcing& forcing,
                     GasAdvectingVelocity& advecting, GasPredictedVelocity& predicted);

// Builds the multigrid hierarchy (structure and eps-independent weights).
void init_pressure_solver(const FluidGrid& grid, PressureSolverState& state);

// --- the gas step -----------------------------------------------------------------------

// Traditional model: the ghost cells take eps_g (and its previous value) of the fluid
// cell they copy or face.
void gas_volume_fraction_ghosts(const FluidGrid& grid, GasVolumeFraction& volume_fraction);

// Turbulent viscosity: mixing length (Nikuradse's l_m) or k-epsilon (C_mu k^2 / epsilon) in
// the interior, the law of the wall with van Driest damping in the wall cells, whose friction
// velocity it writes; laminar model: nu_t = 0. k and epsilon are empty under the mixing length.
void gas_turbulence(const FluidGrid& grid, const GasSolverSettings& settings,
                    const GasVelocity& velocity, const GasCellVelocity& centre,
                    const GasTurbulentEnergy& energy, const GasDissipationRate& dissipation,
                    GasTurbulence& turbulence, GasTurbulenceReport& report);

// --- k-epsilon (docs/gas.md, "k-epsilon"); scheduled before gas_turbulence ----------------

// Sizes k and epsilon for the grid and starts them at the inlet values everywhere.
void init_k_epsilon(const FluidGrid& grid, const GasSolverSettings& settings,
                    GasTurbulentEnergy& energy, GasDissipationRate& dissipation,
                    GasStrainRate& strain);

// 2 S_ij S_ij of each fluid cell from u^n (the production nu_t |S|^2 of both equations).
void gas_strain_rate(const FluidGrid& grid, const GasVelocity& velocity,
                     const GasCellVelocity& centre, GasStrainRate& strain);

// k over the step: implicit (backward Euler) first-order upwind convection through the face
// velocities, diffusion with nu + nu_t / sigma_k, production nu_t |S|^2 explicit and the
// dissipation epsilon/k k point-implicit, solved by Jacobi sweeps (positive for any dt).
// Wall cells take the log-layer value u_tau^2 / sqrt(C_mu); inlet ghosts the inlet k, outlet
// ghosts zero gradient. Resets the transport report.
void gas_k_transport(const FluidGrid& grid, const GasSolverSettings& settings,
                     const GasVelocity& velocity, const GasTurbulence& turbulence,
                     const GasStrainRate& strain, const GasDissipationRate& dissipation,
                     GasTurbulentEnergy& energy, GasTransportReport& report);

// epsilon over the step, the same scheme: diffusion nu + nu_t / sigma_epsilon, production
// C1 C_mu k |S|^2 explicit, destruction C2 epsilon/k epsilon point-implicit (with this step's
// k). Wall cells u_tau^3 / (kappa y).
void gas_epsilon_transport(const FluidGrid& grid, const GasSolverSettings& settings,
                           const GasVelocity& velocity, const GasTurbulence& turbulence,
                           const GasStrainRate& strain, const GasTurbulentEnergy& energy,
                           GasDissipationRate& dissipation, GasTransportReport& report);

// The explicit acceleration of each face over the step: -(grad p^n)/rho + g - S/(eps rho).
void gas_face_forcing(const FluidGrid& grid, const GasSolverSettings& settings,
                      const GasPressure& pressure, const GasVolumeFraction& volume_fraction,
                      const GasMomentumSource& source, GasFaceForcing& forcing);

// The two tangential advecting velocities at each face, frozen at u^n.
void gas_advecting_velocity(const FluidGrid& grid, const GasVelocity& velocity,
                            GasAdvectingVelocity& advecting);

// Effective face viscosity eps_f (nu + nu_t,f).
void gas_face_viscosity(const FluidGrid& grid, const GasSolverSettings& settings,
                        const GasTurbulence& turbulence, const GasVolumeFraction& volume_fraction,
                        GasFaceViscosity& face_viscosity);

// Half the forcing, then convection of u over dt: dimensionally split x, y, z sweeps of
// the flux-limited Lax-Wendroff update, each direction sub-stepped to max_substep_cfl.
// Writes u*.
void gas_convection(const FluidGrid& grid, const GasSolverSettings& settings,
                    const GasVelocity& velocity, const GasAdvectingVelocity& advecting,
                    const GasFaceForcing& forcing, GasPredictedVelocity& predicted,
                    GasConvectionReport& report);

// Diffusion (explicit, sub-stepped; wall terms point-implicit) and the second half of the
// forcing on u*; then the particles' drag point-implicitly with their coefficient B (none
// when B is empty: no particles). Cut-cell walls: laminar model Shortley-Weller at the exact wall
// crossing; mixing-length model the finite-volume wall stress of the law of the wall.
void gas_diffusion_sources(const FluidGrid& grid, const GasSolverSettings& settings,
                           const GasVelocity& velocity, const GasAdvectingVelocity& advecting,
                           const GasFaceViscosity& face_viscosity, const GasTurbulence& turbulence,
                           const GasVolumeFraction& volume_fraction, const GasFaceForcing& forcing,
                           const GasDragCoefficient& drag, GasPredictedVelocity& predicted,
                           GasDiffusionReport& report);

// The weighted Poisson equation for the pressure increment that makes u* divergence free
// through the open face areas (traditional model: face weights times face eps_g, with the
// d eps/dt term); p += increment. MG-preconditioned CG from a zero increment.
void gas_pressure_solve(const FluidGrid& grid, const GasSolverSettings& settings,
                        const GasVolumeFraction& volume_fraction,
                        const GasPredictedVelocity& predicted, PressureSolverState& state,
                        GasPressure& pressure, GasPressureReport& report);

// u = u* - dt/rho grad(increment) on every open interior and outlet face; closed faces 0.
void gas_velocity_correction(const FluidGrid& grid, const GasSolverSettings& settings,
                             const GasPressure& pressure, const GasPredictedVelocity& predicted,
                             GasVelocity& velocity);

// Inlet face velocities (uniform or developed profile) and ghost-cell velocities (inlet:
// inflow; outlet: zero gradient).
void gas_boundary_conditions(const FluidGrid& grid, const GasSolverSettings& settings,
                             GasVelocity& velocity);

// Cell-centre velocity (the mean of each cell's two faces per axis).
void gas_cell_velocity(const FluidGrid& grid, const GasVelocity& velocity, GasCellVelocity& centre);

// Inlet and outlet volume flow (eps-weighted) and the worst cell divergence.
void gas_flux_diagnostics(const FluidGrid& grid, const GasSolverSettings& settings,
                          const GasVelocity& velocity, const GasVolumeFraction& volume_fraction,
                          GasFluxReport& report);

// Traditional model: this step's eps_g becomes the reference of the next d eps/dt.
void gas_volume_fraction_advance(GasVolumeFraction& volume_fraction);

// Collects the step's reports into the run-long monitor (and the pressure-drop history).
void gas_monitor_update(const FluidGrid& grid, const GasClock& clock,
                        const GasSolverSettings& settings, const GasPressure& pressure,
                        const GasTurbulenceReport& turbulence, const GasTransportReport& transport,
                        const GasConvectionReport& convection, const GasDiffusionReport& diffusion,
                        const GasPressureReport& solve, const GasFluxReport& fluxes,
                        const GasFaceForcing& forcing, GasMonitor& monitor);

} // namespace elbow
