// SPDX-License-Identifier: MIT
// Gas quantities at the particles with the coupling kernel (docs/coupling.md): each
// velocity component from its own face lattice, from the usable faces only (open and
// centred in the fluid; never a face in the wall, never a closed face counted as zero),
// and within 1.5 cells of the wall the law of the wall at the particle's exact wall
// distance, for the u_tau of the resolved velocity 1.5 cells off the wall along its own
// normal (the gas's wall model, systems/gas/wall_model.hpp). Pure functions of the static
// grid and plain field arrays.
#pragma once
#include "components/fluid_grid.hpp"
#include "components/pipe_geometry.hpp"
#include "components/vec3.hpp"
#include <cstddef>
#include <cstdint>
#include <vector>

namespace elbow {

// Law of the wall of the gas solver's wall model (systems/gas/wall_function.hpp):
// u+ = y+ below y+ = 11.225, else u+ = ln(9.8 y+) / 0.41, with y+ = y u_tau / nu. Returns
// u_tau u+ (m/s).
double wall_law_speed(double wall_distance, double u_tau, double kinematic_viscosity);

struct InterpolationReport {
  std::uint64_t wall_function = 0;        // particles that got the wall-law profile
  std::uint64_t no_friction_velocity = 0; // in the wall layer, but no resolved reference velocity
  std::uint64_t no_fluid_face = 0;        // components with no usable face in reach (set 0)
};

// The gas velocity at one point, as interpolate_gas_velocity, and the face pressure
// gradient there; adds to the counts.
struct GasAtPoint {
  Vec3 velocity = Vec3::Zero();
  Vec3 grad_p = Vec3::Zero();
  double wall_distance = -1.0;     // m, within one cell of the wall; -1 farther out
  Vec3 wall_normal = Vec3::Zero(); // unit, into the fluid (when wall_distance >= 0)
};
GasAtPoint gas_state_at(const FluidGrid& grid, const PipeSystem& pipe, const Vec3Array& u,
                        const Vec3Array& face_grad_p, double kinematic_viscosity, const Vec3& x,
                        InterpolationReport& counts);

// gas_state_at at `count` points at once (at most gas_state_batch), the same values bit for
// bit: the near-wall points' law-of-the-wall inversions (a chain of logarithms each) run side
// by side instead of one after the other (tests/test_near_wall.cpp).
inline constexpr std::size_t gas_state_batch = 64;
void gas_states_at(const FluidGrid& grid, const PipeSystem& pipe, const Vec3Array& u,
                   const Vec3Array& face_grad_p, double kinematic_viscosity, const Vec3* x,
                   std::size_t count, GasAtPoint* out, InterpolationReport& counts);

// Component a of a face field (values on the cells' minus faces normal to a) at x: the
// kernel-weighted mean over the usable faces, sum w_f u_f / sum w_f. False when no usable
// face is in reach (value left alone).
bool interpolate_face_component(const FluidGrid& grid, int a, const std::vector<double>& face,
                                const Vec3& x, double& value);

// Gas velocity at every particle position (see above). Within y_ref = 1.5 h of the wall the
// resolved velocity v_ref at x + (y_ref - y) n (one y_ref off the wall along the particle's
// own normal n) gives u_tau through the law of the wall and the wall-parallel direction; the
// particle sees the law's speed at its own y along that direction, and v_ref's wall-normal
// part scaled by y / y_ref: continuous at y = y_ref. Particle loops run in parallel from
// `serial_below` particles; each particle writes only its own slot.
InterpolationReport interpolate_gas_velocity(const FluidGrid& grid, const PipeSystem& pipe,
                                             const Vec3Array& u, double kinematic_viscosity,
                                             const Vec3Array& position, Vec3Array& gas_velocity,
                                             std::size_t serial_below = 8192);

// Both at once, from one set of cell lookups per particle: the gas velocity as
// interpolate_gas_velocity and a second face field (the face pressure gradient, for
// f_B = -V_p grad p) as interpolate_face_field.
InterpolationReport interpolate_gas_state(const FluidGrid& grid, const PipeSystem& pipe,
                                          const Vec3Array& u, const Vec3Array& face_grad_p,
                                          double kinematic_viscosity, const Vec3Array& position,
                                          Vec3Array& gas_velocity, Vec3Array& grad_p,
                                          std::size_t serial_below = 8192);

// The pressure gradient on each usable face, (p_c - p_m) / h between the face's two cells
// (the gradient the gas momentum equation uses), 0 on the others.
void face_pressure_gradient(const FluidGrid& grid, const std::vector<double>& p, Vec3Array& grad);

// A face field (e.g. the face pressure gradient) at every particle position, usable faces
// only, no wall function.
InterpolationReport interpolate_face_field(const FluidGrid& grid, const Vec3Array& face,
                                           const Vec3Array& position, Vec3Array& out,
                                           std::size_t serial_below = 8192);

} // namespace elbow
