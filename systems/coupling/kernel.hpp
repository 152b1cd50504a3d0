// SPDX-License-Identifier: MIT
// The coupling kernel (docs/coupling.md): a tensor product of 1-D quadratic B-splines on
// a lattice of spacing h (the cell centres for deposition, the face centres of each
// velocity component for interpolation). Support 3 h per axis (27 nodes), C1-smooth, and
// a partition of unity on the full lattice: sum over nodes of w = 1 for any position.
#pragma once
#include <cmath>
#include <cstdint>

namespace elbow {

// Weights of the three nodes first, first + 1, first + 2 nearest to s (s in node units,
// node k at s = k): with r = s - round(s) in [-1/2, 1/2),
// w = (1/2 - r)^2 / 2, 3/4 - r^2, (1/2 + r)^2 / 2.
struct SplineWeights {
  std::int32_t first = 0;
  double w[3] = {0, 0, 0};
};

// std::fmin(std::fmax(v, -1e9), 1e9) without the two library calls: the same value for
// every input (NaN gives -1e9, as fmax returns its other operand).
inline double clamp_node_index(double v) {
  const double lo = v > -1e9 ? v : -1e9;
  return lo < 1e9 ? lo : 1e9;
}

inline SplineWeights quadratic_bspline(double s) {
  // Clamped so that a position far off any grid still gives valid (far off) node indices.
  const double nearest = clamp_node_index(std::floor(s + 0.5));
  const double r = s - nearest;
  SplineWeights out;
  out.first = std::int32_t(nearest) - 1;
  const double a = 0.5 - r, b = 0.5 + r;
  out.w[0] = 0.5 * a * a;
  out.w[1] = 0.75 - r * r;
  out.w[2] = 0.5 * b * b;
  return out;
}

} // namespace elbow
