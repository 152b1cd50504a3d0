// SPDX-License-Identifier: MIT
// Load-time checks that what a scene asks to place fits in its pipe: initial particles
// ([[particle]], particles.file) and the inlet's solids volume fraction.
#pragma once
#include "components/pipe_geometry.hpp"
#include "components/vec3.hpp"
#include <string>

namespace elbow {

// Random close packing of equal spheres: no arrangement of them is denser in bulk.
inline constexpr double random_close_packing = 0.64;
// Random sequential addition of equal spheres jams here (Torquato, Uche & Stillinger 2006):
// the inlet places particles at random without moving them, and measured saturates at
// G_s = 0.38 rho_p v (tests/scenes/pipe_inlet.toml: 2990 of 3300 kg/(m^2 s) at 7 m/s).
inline constexpr double random_insertion_jamming = 0.38;

// Why a particle of radius r centred at x cannot start in the pipe, or an empty message if it can:
// it is wider than the pipe, its centre lies outside, or it overlaps the wall by more than
// overlap_limit of its radius (dem.overlap_warning; a restart's resting contacts are fine).
struct FitProblem {
  std::string message; // empty: it fits
  bool radius = false; // the radius is at fault (else the position)
};
FitProblem particle_fit_problem(const PipeSystem& pipe, const Vec3& x, double r,
                                double overlap_limit);

// Solids volume fraction the inlet must reach over its face: G_s / (rho_p v).
double inlet_solids_fraction(double mass_flux, double density, double velocity);

} // namespace elbow
