// SPDX-License-Identifier: MIT
// Point and plane samples of the gas fields (probes, tests, diagnostics).
#pragma once
#include "components/fluid_grid.hpp"
#include "components/gas_fields.hpp"

namespace elbow {

// Area-weighted mean pressure of the fluid cells on the inlet plane, Pa. The outlet is at
// p = 0, so this is the pressure drop of the pipe system (gravity included if set).
double gas_inlet_pressure(const FluidGrid& grid, const GasPressure& pressure);

// Volume flow through the plane x_axis = coordinate (the grid face plane nearest to it).
double gas_plane_flux(const FluidGrid& grid, const GasVelocity& velocity, int axis,
                      double coordinate);

// Velocity at a point (trilinear on the staggered components, closed faces count as 0).
Vec3 gas_sample_velocity(const FluidGrid& grid, const GasVelocity& velocity, const Vec3& x);

// Pressure at the cell containing x (nearest cell value), Pa; NaN outside the grid.
double gas_sample_pressure(const FluidGrid& grid, const GasPressure& pressure, const Vec3& x);

} // namespace elbow
