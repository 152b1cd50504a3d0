// SPDX-License-Identifier: MIT
#include "engine/scene/particle_fit.hpp"
#include <fmt/format.h>
#include <limits>

namespace elbow {

FitProblem particle_fit_problem(const PipeSystem& pipe, const Vec3& x, double r,
                                double overlap_limit) {
  if (r >= pipe.radius)
    return {fmt::format("radius {:g} m does not fit in the pipe (radius {:g} m)", r, pipe.radius),
            true};
  const double d = pipe_signed_distance(pipe, x); // < 0 inside
  if (d > 0) return {fmt::format("centre lies outside the pipe, {:.3g} m beyond its wall", d)};
  const double overlap = r + d;
  if (overlap > overlap_limit * r)
    return {
        fmt::format("overlaps the pipe wall by {:.3g} of its radius (dem.overlap_warning = {:g}): "
                    "move it at least {:.3g} m further in",
                    overlap / r, overlap_limit, overlap - overlap_limit * r)};
  return {};
}

double inlet_solids_fraction(double mass_flux, double density, double velocity) {
  if (mass_flux <= 0) return 0;
  return velocity > 0 ? mass_flux / (density * velocity) : std::numeric_limits<double>::infinity();
}

} // namespace elbow
