// SPDX-License-Identifier: MIT
// The coupling as systems of the DEM and gas stages (docs/coupling.md). Time
// contract: the DEM advances over [t_k, t_k+1] on the frozen gas field of t_k; every
// `refresh_steps` sub-steps each particle's gas state (velocity at the particle, f_B,
// eps_g) is evaluated on that field, and the drag is recomputed every sub-step from it and
// the particle's own velocity. Each particle sums what it owes the gas over the sub-steps
// and pays it into the interval accumulators, at the mean of its positions over them, when
// the interval closes (or when it leaves the pipe); the gas
// step to t_k+1 then takes S and the drag coefficient B as the means over the interval's
// sub-steps, and (traditional model) eps_g at t_k+1 beside eps_g at t_k.
#pragma once
#include "components/contacts.hpp"
#include "components/coupling.hpp"
#include "components/coupling_stencils.hpp"
#include "components/fluid_grid.hpp"
#include "components/gas_fields.hpp"
#include "components/gas_settings.hpp"
#include "components/particles.hpp"
#include "components/population.hpp"
#include "components/settings.hpp"
#include "components/walls.hpp"

namespace elbow {

// True on the DEM steps that refresh the gas state: the first of every refresh_steps
// steps of a gas interval (DEM steps are numbered from 1).
inline bool coupling_refresh_step(const CouplingSettings& s, const DemClock& clock) {
  return (clock.step - 1) % s.refresh_steps == 0;
}

// DEM step, after the drift. On a refresh step every particle's gas state is evaluated on
// the frozen field; between refreshes only new rows (evaluated == 0).
void coupling_refresh(const FluidGrid& grid, const Walls& walls, const CouplingSettings& settings,
                      const DemClock& clock, const FrozenGasField& field,
                      const ParticleState& state, const ParticleProperties& props,
                      ParticleGasState& gas_state, CouplingReport& report);

// DEM step: the gas force on each particle, f = beta (u - v) + f_B with beta from the drag
// law at the current slip (Re with eps_g in the traditional model), into FluidForces; the
// part owed to the gas (traditional: the drag; simplified: drag + f_B, Zhou et al. 2010 "model A"),
// beta and the position are added to the particle's pending sums; the felt sums to the
// accumulator.
void fluid_force(const CouplingSettings& settings, const DemSettings& dem,
                 const ParticleState& state, const ParticleProperties& props,
                 ParticleGasState& gas_state, FluidForces& fluid, CouplingAccumulator& accumulator);

// DEM step, before outlet_removal: the particles about to leave the pipe pay their pending
// sums into the accumulators (one stencil each, at the mean position of the sums, slot
// order), so none of the reaction is lost.
void coupling_pay_leaving(const FluidGrid& grid, const Walls& walls, const ParticleState& state,
                          const WallContacts& wall_contacts, ParticleGasState& gas_state,
                          CouplingAccumulator& accumulator, CouplingReport& report);

// After the interval's DEM sub-steps (before the gas step that takes the reaction, or
// after the one that ran beside them): closes the interval. Every particle pays its pending sums at
// its mean position over the interval; S and B become the accumulators over the interval's
// sub-steps; traditional model: eps_g at the end of the interval from the solids volume (clamped to
// the floor, counted). Records the momentum exchanged and the particle count.
void coupling_close_interval(const FluidGrid& grid, const CouplingSettings& settings,
                             const DemClock& clock, const FrozenGasField& field,
                             const ParticleCounts& counts, const ParticleState& state,
                             const ParticleProperties& props, ParticleGasState& gas_state,
                             CellStencils& stencils, CouplingAccumulator& accumulator,
                             GasMomentumSource& source, GasDragCoefficient& drag,
                             GasVolumeFraction& volume_fraction, CouplingReport& report);

// Before the next interval's DEM sub-steps: freezes the gas field they will see (velocity,
// cell-centre velocity, face pressure gradient for f_B, eps_g) at its time. Nothing of an
// older gas step: the particles' wall-layer u_tau comes from this velocity itself.
void coupling_freeze_gas_field(const FluidGrid& grid, const GasClock& clock,
                               const GasSolverSettings& gas, const GasVelocity& velocity,
                               const GasCellVelocity& centre, const GasPressure& pressure,
                               const GasVolumeFraction& volume_fraction, FrozenGasField& field);

// Before the first DEM step: sizes the accumulators and (traditional model) sets eps_g at
// t = 0 at both ends of the first interval. The caller then freezes the initial field.
void coupling_initial_state(const FluidGrid& grid, const CouplingSettings& settings,
                            const ParticleState& state, const ParticleProperties& props,
                            CellStencils& stencils, CouplingAccumulator& accumulator,
                            GasDragCoefficient& drag, GasVolumeFraction& volume_fraction,
                            CouplingReport& report);

} // namespace elbow
