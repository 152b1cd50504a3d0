// SPDX-License-Identifier: MIT
// Where the pressure loss is made: a momentum balance of each pipe section (inlet leg,
// bend, outlet leg, ...) of the gas field, and the bend's loss coefficient beyond
// straight-pipe friction. A diagnostic over the current fields (summary.json, tests).
#pragma once
#include "components/fluid_grid.hpp"
#include "components/gas_fields.hpp"
#include "components/gas_settings.hpp"
#include "components/pipe_geometry.hpp"
#include <string>
#include <vector>

namespace elbow {

// The control volume of one section is the set of fluid cells whose centre lies on it (by
// centreline arc length); its boundary is made of grid faces. Forces on the gas in N.
// Steady state: end_pressure + wall_pressure + wall_shear + weight = momentum_out - in,
// up to `residual` (the interior viscous stress across the end faces and discretisation).
struct GasSectionBalance {
  std::string name;              // "inlet leg", "bend 1", "outlet leg", "leg 2", ...
  double s_begin = 0, s_end = 0; // centreline arc length, m
  double p_in = 0, p_out = 0;    // area-mean pressure on the entry / exit faces, Pa
  Vec3 axis_in{0, 0, 0}, axis_out{0, 0, 0};
  Vec3 end_pressure{0, 0, 0};    // pressure on the entry and exit faces
  Vec3 wall_pressure{0, 0, 0};   // pressure on the wall (cut cells)
  Vec3 wall_shear{0, 0, 0};      // wall stress of the law of the wall
  Vec3 weight{0, 0, 0};          // rho_g g V
  Vec3 momentum_change{0, 0, 0}; // momentum flux out - in
  Vec3 residual{0, 0, 0};        // forces - momentum change
  double wall_shear_axial = 0;   // legs: shear force along the flow (negative: drag), N
  // Along the flow: the wall shear on each cell along its flow direction (a leg's axis, a
  // bend's centreline tangent at the cell), and the momentum flux out along the exit axis
  // less the flux in along the entry axis, N (the gas-only terms of the pressure breakdown).
  double wall_shear_along_flow = 0, momentum_along_flow = 0;
  double friction_blasius = 0; // Blasius friction loss of the section's length, Pa
  double hydrostatic = 0;      // rho g (z_out - z_in), Pa
  double excess_loss = 0;      // (p_in - p_out) - friction_blasius - hydrostatic, Pa
};

// One bend's share of the loss: the excess loss of its section and of the leg after it
// (where the flow recovers, up to the next bend), K = excess / q, and the equivalent length
// of straight pipe that loses as much, K D / f with Blasius' f: what a bend adds to the line.
struct BendLoss {
  std::string name;
  double excess_loss = 0; // Pa
  double loss_coefficient = 0;
  double equivalent_length = 0; // m
};

struct GasLossBreakdown {
  std::vector<GasSectionBalance> sections;
  std::vector<BendLoss> bends;
  double pipe_radius = 0;      // m
  double bulk_velocity = 0;    // inlet flow / inlet area, m/s
  double dynamic_pressure = 0; // q = rho U^2 / 2, Pa
  double reynolds = 0;
  double blasius_gradient = 0; // Pa/m at the bulk velocity
  // Over the whole pipe (inlet to outlet faces) and between the pressure stations one
  // diameter inside each end (summary's pressure_drop_Pa):
  double total_drop = 0, station_drop = 0;
  double station_length = 0;
  double station_friction = 0;    // Blasius friction over station_length, Pa
  double station_hydrostatic = 0; // rho g dz between the stations, Pa
  // Loss coefficient of the bends beyond straight-pipe friction and the hydrostatic head,
  // from the station drop: K = (dp - f L/D q - rho g dz) / q.
  double bend_loss_coefficient = 0;
};

GasLossBreakdown gas_loss_breakdown(const FluidGrid& grid, const GasSolverSettings& settings,
                                    const PipeSystem& pipe, const GasVelocity& velocity,
                                    const GasPressure& pressure, const GasTurbulence& turbulence);

} // namespace elbow
