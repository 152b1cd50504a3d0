// SPDX-License-Identifier: MIT
// The world: one instance of every component type (docs/design.md, "Data and state").
// Systems never see the world; the scheduler hands each system exactly the components its
// signature names.
#pragma once
#include "components/contacts.hpp"
#include "components/coupling.hpp"
#include "components/coupling_stencils.hpp"
#include "components/diagnostics.hpp"
#include "components/fluid_grid.hpp"
#include "components/gas_fields.hpp"
#include "components/gas_reports.hpp"
#include "components/gas_settings.hpp"
#include "components/line_holdup.hpp"
#include "components/materials.hpp"
#include "components/particles.hpp"
#include "components/pipe_wall_cells.hpp"
#include "components/population.hpp"
#include "components/pressure_solver.hpp"
#include "components/probes.hpp"
#include "components/settings.hpp"
#include "components/wall_wear.hpp"
#include "components/walls.hpp"
#include <array>
#include <string_view>
#include <tuple>

namespace elbow {

using ComponentTypes =
    std::tuple<ParticleState, ParticleProperties, WallForces, ContactForces, FluidForces,
               WallContacts, NeighbourList, Walls, MaterialTable, DemSettings, DemClock, GasClock,
               Diagnostics, ImpactMonitor, Inlet, ParticleCounts, ProbeSet, PipeWallCells,
               WearSettings, WallWear, FluidGrid, GasSolverSettings, GasVelocity, GasCellVelocity,
               GasPressure, GasTurbulence, GasTurbulentEnergy, GasDissipationRate, GasStrainRate,
               GasTransportReport, GasVolumeFraction, GasMomentumSource, GasFaceViscosity,
               GasFaceForcing, GasAdvectingVelocity, GasPredictedVelocity, PressureSolverState,
               GasTurbulenceReport, GasConvectionReport, GasDiffusionReport, GasPressureReport,
               GasFluxReport, GasMonitor, GasDragCoefficient, CouplingSettings, ParticleGasState,
               CellStencils, CouplingAccumulator, FrozenGasField, CouplingReport, LineHoldup>;

// Every component says what a restart does with it and declares its name beside its struct
// (components/fields.hpp): a new component that does not, does not compile.
template <class... Ts>
constexpr auto names_of(std::tuple<Ts...>*) {
  static_assert((DeclaresPersistence<Ts> && ...),
                "every component declares component_name and persistence (components/fields.hpp)");
  static_assert(((Ts::persistence != Persistence::state || DeclaresFields<Ts>)&&...),
                "a component whose state evolves declares the fields a restart file stores");
  return std::array<std::string_view, sizeof...(Ts)>{Ts::component_name...};
}
inline constexpr auto component_names = names_of(static_cast<ComponentTypes*>(nullptr));

template <class T, class Tuple>
struct tuple_index;
template <class T, class... Ts>
struct tuple_index<T, std::tuple<Ts...>> {
  static constexpr std::size_t value = [] {
    constexpr bool same[] = {std::is_same_v<T, Ts>...};
    for (std::size_t i = 0; i < sizeof...(Ts); ++i)
      if (same[i]) return i;
    return sizeof...(Ts);
  }();
  static_assert(value < sizeof...(Ts), "type is not a registered component");
};

template <class T>
constexpr std::size_t component_index() {
  return tuple_index<T, ComponentTypes>::value;
}

struct World {
  ComponentTypes components;
  template <class T>
  T& get() {
    return std::get<T>(components);
  }
  template <class T>
  const T& get() const {
    return std::get<T>(components);
  }
};

} // namespace elbow
