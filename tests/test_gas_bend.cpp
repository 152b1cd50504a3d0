// SPDX-License-Identifier: MIT
// Gas flow through a bend: the 3D features the particle rope depends on. References:
// Dean (1927) and the measurements of Sudo, Sumida & Hibara (1998, 90 degree bend, R/D = 2):
// past the bend the streamwise velocity peaks near the outer wall, and a pair of
// counter-rotating (Dean) vortices carries the core fluid from the inner towards the outer
// wall, returning along the side walls; the flow is mirror symmetric about the bend plane.
// Shortened H-V bend (0.1 m in, 0.2 m out) on the default 5 mm grid, 11.9 m/s, 0.25 s
// (about 8 flow-through times of the bend region) to keep the test fast.
#include "engine/core/gas_stage.hpp"
#include "systems/gas/gas_sampling.hpp"
#include <cmath>
#include <doctest/doctest.h>

using namespace elbow;

TEST_CASE("gas: bend flow has the outer-wall velocity peak and symmetric Dean vortices") {
  const PipeSystem pipe = build_single_bend_pipe(0.05, 0.1, 0.05, 0.2);
  GasSolverSettings s;
  s.inlet_velocity = 11.9;
  s.inlet_profile = InletProfile::developed;
  GasRig gas(pipe, s);
  gas.steps(500);
  // cross-section one diameter past the bend exit: outlet leg axis x = 0.15, flow +z;
  // the outer wall is at x = 0.175, the inner at x = 0.125
  const double z = 0.05 + 0.05, xa = 0.15, R = 0.025;
  auto U = [&](double x, double y) {
    return gas_sample_velocity(gas.grid(), gas.velocity(), Vec3(x, y, z));
  };
  const double u_outer = U(xa + 0.5 * R, 0).z(), u_inner = U(xa - 0.5 * R, 0).z();
  MESSAGE("1 D past the bend: u_z outer " << u_outer << ", inner " << u_inner
                                          << ", core secondary u_x " << U(xa, 0).x());
  CHECK(u_outer > 1.2 * u_inner);
  // core secondary flow from the inner towards the outer wall, return along the sides
  CHECK(U(xa, 0).x() > 0.05 * s.inlet_velocity);
  CHECK(U(xa + 0.3 * R, 0.8 * R).x() < U(xa, 0).x());
  // mirror symmetry about the bend plane y = 0
  double asym = 0, scale = 0;
  for (double x : {xa - 0.6 * R, xa, xa + 0.6 * R})
    for (double y : {0.2 * R, 0.5 * R, 0.8 * R}) {
      const Vec3 a = U(x, y), b = U(x, -y);
      asym = std::max(
          {asym, std::abs(a.x() - b.x()), std::abs(a.y() + b.y()), std::abs(a.z() - b.z())});
      scale = std::max(scale, std::abs(a.y()));
    }
  CHECK(scale > 0.02 * s.inlet_velocity); // there is a side-wall (y) secondary flow
  // exact up to the pressure tolerance: the multigrid aggregation (pairs of cells by index
  // parity) is not itself mirror symmetric, so the solution is symmetric to ~1e-5 U
  CHECK(asym < 1e-4 * s.inlet_velocity);
}
