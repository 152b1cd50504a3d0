// SPDX-License-Identifier: MIT
// Nikuradse's mixing length of a pipe (docs/gas.md, "Turbulence"): the mixing-length closure's
// l_m, and the length scale of the k-epsilon model's developed inlet.
#pragma once
#include <algorithm>

namespace elbow::gas {

// l_m / R = 0.14 - 0.08 (1 - y/R)^2 - 0.06 (1 - y/R)^4 at wall distance y (capped at R).
inline double nikuradse_mixing_length(double y, double R) {
  const double eta = std::clamp(1.0 - y / R, 0.0, 1.0);
  const double e2 = eta * eta;
  return R * (0.14 - 0.08 * e2 - 0.06 * e2 * e2);
}

} // namespace elbow::gas
