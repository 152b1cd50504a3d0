// SPDX-License-Identifier: MIT
#include "systems/coupling/interpolation.hpp"
#include "systems/coupling/kernel.hpp"
#include "systems/gas/grid_lookup.hpp"
#include "systems/gas/wall_function.hpp"
#include "systems/gas/wall_model.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace elbow {
namespace {

using grid_lookup::cell_at;
using grid_lookup::lattice_index;

// The stored cell containing x, -1 if none.
std::int32_t containing_cell(const FluidGrid& g, const Vec3& x) {
  int idx[3];
  for (int a = 0; a < 3; ++a) {
    idx[a] = lattice_index(g, a, int(std::floor((x[a] - g.origin[a]) / g.h)));
    if (idx[a] < 0) return -1;
  }
  return cell_at(g, idx[0], idx[1], idx[2]);
}

template <class Body>
void particle_ranges(std::size_t n, std::size_t serial_below, Body&& body) {
  for_each_particle_range(n, serial_below, default_particle_grain, body);
}

// The 4 x 4 x 4 block of stored cells that holds the 27-node stencils of all three face
// lattices and of the cell-centre lattice at one position (one set of lookups for all).
struct CellBlock {
  int lo[3];
  std::int32_t q[4][4][4]; // [k][j][i], -1 off the grid or not stored
};

// Spline weights at x of the face lattices along each axis: an a-face lattice has its nodes
// at whole cells along a and at cell centres along the other two axes, so the three
// lattices share six 1-D splines.
struct FaceSplines {
  SplineWeights along[3];  // axis b for the b-face lattice (node at a whole cell)
  SplineWeights across[3]; // axis b for the other two lattices (node at a cell centre)
  explicit FaceSplines(const FluidGrid& g, const Vec3& x) {
    for (int b = 0; b < 3; ++b) {
      const double s = (x[b] - g.origin[b]) / g.h;
      along[b] = quadratic_bspline(s - 0.0);
      across[b] = quadratic_bspline(s - 0.5);
    }
  }
  // Spline weights of component a's face lattice along each axis.
  void of_component(int a, SplineWeights s[3]) const {
    for (int b = 0; b < 3; ++b)
      s[b] = b == a ? along[b] : across[b];
  }
};

void gather_block(const FluidGrid& g, const Vec3& x, CellBlock& block) {
  // Dense offsets of the four planes along each axis (-1: off the grid).
  std::int64_t off[3][4];
  const std::int64_t stride[3] = {1, g.dims[0], std::int64_t(g.dims[0]) * g.dims[1]};
  for (int b = 0; b < 3; ++b) {
    const double s = (x[b] - g.origin[b]) / g.h;
    // (clamped like quadratic_bspline: far off the grid, or not finite, gives no cell)
    block.lo[b] = int(clamp_node_index(std::floor(s))) - 1;
    for (int k = 0; k < 4; ++k) {
      const int i = lattice_index(g, b, block.lo[b] + k);
      off[b][k] = i < 0 ? -1 : i * stride[b];
    }
  }
  const std::int32_t* dense = g.dense.data();
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j) {
      const bool plane = off[2][k] >= 0 && off[1][j] >= 0;
      const std::int64_t base = off[2][k] + off[1][j];
      for (int i = 0; i < 4; ++i)
        block.q[k][j][i] = plane && off[0][i] >= 0 ? dense[base + off[0][i]] : -1;
    }
}

// sum w_f u_f / sum w_f over the usable faces of component a's stencil.
bool block_component(const FluidGrid& g, int a, const std::vector<double>& face, const Vec3& x,
                     const CellBlock& block, double& value) {
  SplineWeights s[3];
  FaceSplines(g, x).of_component(a, s);
  const int di = s[0].first - block.lo[0], dj = s[1].first - block.lo[1],
            dk = s[2].first - block.lo[2];
  const std::uint8_t* usable = g.usable[a].data();
  const double* u = face.data();
  // Row by row (three nodes along x), so that the sums are short chains: 9 additions each
  // instead of 27 in a row.
  double num = 0.0, den = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int b = 0; b < 3; ++b) {
      const std::int32_t* row = block.q[dk + c][dj + b] + di;
      double rn = 0.0, rd = 0.0;
      for (int i = 0; i < 3; ++i) {
        const std::int32_t q = row[i];
        const bool use = q >= 0 && usable[q];
        const double w = use ? s[0].w[i] : 0.0;
        rn += w * (use ? u[q] : 0.0);
        rd += w;
      }
      const double wyz = s[1].w[b] * s[2].w[c];
      num += wyz * rn;
      den += wyz * rd;
    }
  if (!(den > 0.0)) return false;
  value = num / den;
  return true;
}

// Both fields share the lattices, the usable masks and so the weight sums: one pass each
// component, sum w_f u_f / sum w_f and (Two) sum w_f v_f / sum w_f. Counts missing components.
template <bool Two>
Vec3 interpolate_face_fields(const FluidGrid& g, const Vec3Array& face,
                             const Vec3Array* second_face, const Vec3& x, const CellBlock& block,
                             Vec3* second, std::uint64_t& missing) {
  Vec3 out = Vec3::Zero();
  if constexpr (Two) *second = Vec3::Zero();
  const FaceSplines splines(g, x);
  for (int a = 0; a < 3; ++a) {
    SplineWeights s[3];
    splines.of_component(a, s);
    const int di = s[0].first - block.lo[0], dj = s[1].first - block.lo[1],
              dk = s[2].first - block.lo[2];
    const std::uint8_t* usable = g.usable[a].data();
    const double* u = face.component(a);
    const double* v = Two ? second_face->component(a) : nullptr;
    double num = 0.0, num2 = 0.0, den = 0.0;
    for (int c = 0; c < 3; ++c)
      for (int b = 0; b < 3; ++b) {
        const std::int32_t* row = block.q[dk + c][dj + b] + di;
        double rn = 0.0, rn2 = 0.0, rd = 0.0;
        for (int i = 0; i < 3; ++i) {
          const std::int32_t q = row[i];
          if (q < 0 || !usable[q]) continue;
          const double w = s[0].w[i];
          rn += w * u[q];
          if constexpr (Two) rn2 += w * v[q];
          rd += w;
        }
        const double wyz = s[1].w[b] * s[2].w[c];
        num += wyz * rn;
        if constexpr (Two) num2 += wyz * rn2;
        den += wyz * rd;
      }
    if (!(den > 0.0)) {
      missing += Two ? 2 : 1;
      continue;
    }
    out[a] = num / den;
    if constexpr (Two) (*second)[a] = num2 / den;
  }
  return out;
}

// One face field at x.
Vec3 interpolate_faces(const FluidGrid& g, const Vec3Array& face, const Vec3& x,
                       const CellBlock& block, std::uint64_t& missing) {
  return interpolate_face_fields<false>(g, face, nullptr, x, block, nullptr, missing);
}

} // namespace

double wall_law_speed(double y, double u_tau, double nu) {
  return wall_law::speed_at(y, u_tau, nu); // the gas solver's own law of the wall
}

bool interpolate_face_component(const FluidGrid& g, int a, const std::vector<double>& face,
                                const Vec3& x, double& value) {
  CellBlock block;
  gather_block(g, x, block);
  return block_component(g, a, face, x, block, value);
}

namespace {
// A point in the wall layer whose velocity waits for the law of the wall: its distance y, its
// wall normal n, and the reference velocity's wall-normal part, wall-parallel part and speed.
struct WallLayerPoint {
  bool pending = false;
  double y = 0, normal_part = 0, speed = 0;
  Vec3 n = Vec3::Zero(), along = Vec3::Zero();
};

// The gas velocity at x and, when `second` is given, a second face field from the same block
// of cell lookups. Within y_ref = 1.5 h of the wall (docs/coupling.md, "The wall layer") the
// velocity is the law of the wall at the particle's own distance y: the resolved velocity
// v_ref at the particle's reference point x + (y_ref - y) n, one y_ref off the wall along
// its own normal, gives u_tau (the law inverted at y_ref, as the gas's wall shear) and the
// wall-parallel direction; the wall-normal part is v_ref's scaled by y / y_ref. At y = y_ref
// this is v_ref itself, so the profile meets the interpolated field without a jump.
// This part stops before the law's inversion: where the law applies, `layer` is pending and
// wall_layer_velocity gives the velocity from u_tau.
Vec3 gas_velocity_before_law(const FluidGrid& g, const PipeSystem& pipe, const Vec3Array& u,
                             const Vec3Array* second, const Vec3& x, Vec3* second_out,
                             InterpolationReport& counts, GasAtPoint* wall_out,
                             WallLayerPoint& layer) {
  CellBlock block;
  gather_block(g, x, block);
  Vec3 v = second ? interpolate_face_fields<true>(g, u, second, x, block, second_out,
                                                  counts.no_fluid_face)
                  : interpolate_faces(g, u, x, block, counts.no_fluid_face);
  const double y_ref = wall_model::reference_distance(g);
  // The wall distance is 1-Lipschitz: y(x) >= y(centre) - |x - centre|. Only where that
  // bound is below y_ref does the exact wall query run.
  const std::int32_t q = containing_cell(g, x);
  PipeWallPoint w;
  bool near = q < 0;
  if (!near) {
    const Vec3 centre = cell_centre(g, std::size_t(q));
    near = g.wall_distance[q] - (x - centre).norm() < y_ref;
  }
  if (!near || !pipe_wall_query_within(pipe, x, y_ref, w)) return v;
  const double y = -w.signed_distance;
  if (!(y > 0.0 && y < y_ref)) return v;
  const Vec3& n = w.normal;
  if (wall_out && y < g.h) {
    wall_out->wall_distance = y;
    wall_out->wall_normal = n;
  }
  CellBlock ref_block;
  const Vec3 x_ref = x + (y_ref - y) * n;
  gather_block(g, x_ref, ref_block);
  std::uint64_t ref_missing = 0;
  const Vec3 v_ref = interpolate_faces(g, u, x_ref, ref_block, ref_missing);
  const double normal_part = v_ref.dot(n);
  const Vec3 along = v_ref - normal_part * n;
  const double speed = along.norm();
  if (ref_missing > 0 || !(speed > 0.0)) {
    ++counts.no_friction_velocity; // keeps the interpolated velocity
    return v;
  }
  layer = WallLayerPoint{true, y, normal_part, speed, n, along};
  return v;
}

// The law of the wall at the point's own distance, for the u_tau inverted at y_ref.
Vec3 wall_layer_velocity(const WallLayerPoint& layer, double y_ref, double u_tau, double nu) {
  return (layer.y / y_ref) * layer.normal_part * layer.n +
         (wall_law_speed(layer.y, u_tau, nu) / layer.speed) * layer.along;
}

Vec3 gas_velocity_at(const FluidGrid& g, const PipeSystem& pipe, const Vec3Array& u,
                     const Vec3Array* second, double nu, const Vec3& x, Vec3* second_out,
                     InterpolationReport& counts, GasAtPoint* wall_out = nullptr) {
  WallLayerPoint layer;
  const Vec3 v =
      gas_velocity_before_law(g, pipe, u, second, x, second_out, counts, wall_out, layer);
  if (!layer.pending) return v;
  const double y_ref = wall_model::reference_distance(g);
  const double u_tau = wall_law::converged_friction_velocity(layer.speed, y_ref, nu);
  ++counts.wall_function;
  return wall_layer_velocity(layer, y_ref, u_tau, nu);
}

// The gas velocity at each particle and, when `second` is given, a second face field.
InterpolationReport gas_at_particles(const FluidGrid& g, const PipeSystem& pipe, const Vec3Array& u,
                                     const Vec3Array* second, double nu, const Vec3Array& position,
                                     Vec3Array& gas_velocity, Vec3Array* second_out,
                                     std::size_t serial_below) {
  const std::size_t n = position.size();
  gas_velocity.resize(n);
  if (second_out) second_out->resize(n);
  std::atomic<std::uint64_t> wall{0}, no_tau{0}, missing{0};
  particle_ranges(n, serial_below, [&](std::size_t begin, std::size_t end) {
    InterpolationReport c;
    for (std::size_t p = begin; p < end; ++p) {
      Vec3 other = Vec3::Zero();
      gas_velocity.set(p, gas_velocity_at(g, pipe, u, second, nu, position.get(p), &other, c));
      if (second) second_out->set(p, other);
    }
    wall.fetch_add(c.wall_function, std::memory_order_relaxed);
    no_tau.fetch_add(c.no_friction_velocity, std::memory_order_relaxed);
    missing.fetch_add(c.no_fluid_face, std::memory_order_relaxed);
  });
  return {wall.load(), no_tau.load(), missing.load()};
}
} // namespace

GasAtPoint gas_state_at(const FluidGrid& g, const PipeSystem& pipe, const Vec3Array& u,
                        const Vec3Array& face_grad_p, double nu, const Vec3& x,
                        InterpolationReport& counts) {
  GasAtPoint out;
  out.velocity = gas_velocity_at(g, pipe, u, &face_grad_p, nu, x, &out.grad_p, counts, &out);
  return out;
}

void gas_states_at(const FluidGrid& g, const PipeSystem& pipe, const Vec3Array& u,
                   const Vec3Array& face_grad_p, double nu, const Vec3* x, std::size_t count,
                   GasAtPoint* out, InterpolationReport& counts) {
  if (count > gas_state_batch) throw std::invalid_argument("gas_states_at: batch too large");
  WallLayerPoint layer[gas_state_batch];
  std::size_t pending[gas_state_batch];
  double speed[gas_state_batch], y_ref_of[gas_state_batch], u_tau[gas_state_batch];
  std::uint8_t running[gas_state_batch];
  const double y_ref = wall_model::reference_distance(g);
  std::size_t m = 0;
  for (std::size_t k = 0; k < count; ++k) {
    out[k] = GasAtPoint{};
    out[k].velocity = gas_velocity_before_law(g, pipe, u, &face_grad_p, x[k], &out[k].grad_p,
                                              counts, &out[k], layer[k]);
    if (!layer[k].pending) continue;
    pending[m] = k;
    speed[m] = layer[k].speed;
    y_ref_of[m] = y_ref;
    ++m;
  }
  wall_law::converged_friction_velocities(m, speed, y_ref_of, nu, u_tau, running);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t k = pending[j];
    out[k].velocity = wall_layer_velocity(layer[k], y_ref, u_tau[j], nu);
    ++counts.wall_function;
  }
}

InterpolationReport interpolate_gas_velocity(const FluidGrid& g, const PipeSystem& pipe,
                                             const Vec3Array& u, double nu,
                                             const Vec3Array& position, Vec3Array& gas_velocity,
                                             std::size_t serial_below) {
  return gas_at_particles(g, pipe, u, nullptr, nu, position, gas_velocity, nullptr, serial_below);
}

InterpolationReport interpolate_gas_state(const FluidGrid& g, const PipeSystem& pipe,
                                          const Vec3Array& u, const Vec3Array& face_grad_p,
                                          double nu, const Vec3Array& position,
                                          Vec3Array& gas_velocity, Vec3Array& grad_p,
                                          std::size_t serial_below) {
  return gas_at_particles(g, pipe, u, &face_grad_p, nu, position, gas_velocity, &grad_p,
                          serial_below);
}

void face_pressure_gradient(const FluidGrid& g, const std::vector<double>& p, Vec3Array& grad) {
  grad.assign(g.n_cells);
  std::vector<double>* comp[3] = {&grad.x, &grad.y, &grad.z};
  for (int a = 0; a < 3; ++a)
    for (std::size_t c = 0; c < g.n_cells; ++c) {
      const std::int32_t m = g.nb[dir_minus(a)][c];
      (*comp[a])[c] = g.usable[a][c] && m >= 0 ? (p[c] - p[m]) / g.h : 0.0;
    }
}

InterpolationReport interpolate_face_field(const FluidGrid& g, const Vec3Array& face,
                                           const Vec3Array& position, Vec3Array& out,
                                           std::size_t serial_below) {
  const std::size_t n = position.size();
  out.resize(n);
  std::atomic<std::uint64_t> missing{0};
  particle_ranges(n, serial_below, [&](std::size_t begin, std::size_t end) {
    std::uint64_t missing_n = 0;
    for (std::size_t p = begin; p < end; ++p) {
      CellBlock block;
      gather_block(g, position.get(p), block);
      out.set(p, interpolate_faces(g, face, position.get(p), block, missing_n));
    }
    missing.fetch_add(missing_n, std::memory_order_relaxed);
  });
  InterpolationReport r;
  r.no_fluid_face = missing.load();
  return r;
}

} // namespace elbow
