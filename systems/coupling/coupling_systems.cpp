// SPDX-License-Identifier: MIT
#include "systems/coupling/coupling_systems.hpp"
#include "systems/coupling/deposition.hpp"
#include "systems/coupling/drag.hpp"
#include "systems/coupling/interpolation.hpp"
#include "systems/flag_scan.hpp"
#include "systems/gas/wall_model.hpp"
#include "systems/outlet.hpp"
#include "systems/parallel.hpp"
#include <algorithm>
#include <atomic>
#include <numbers>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace elbow {
namespace {

constexpr std::size_t refresh_grain = 64; // ~30 us of work per task

// eps_g at a particle: the cell field weighted with its deposition weights W_pc (the
// adjoint of the deposition), sum_c W_pc eps_c with W_pc = weight_c V_c.
double eps_at(const FluidGrid& g, const std::int32_t* cell, const double* weight,
              const std::vector<double>& eps) {
  const double h3 = g.h * g.h * g.h;
  double sum = 0.0, total = 0.0;
  for (std::size_t e = 0; e < CellStencils::width && cell[e] >= 0; ++e) {
    const double w = weight[e] * g.volume_fraction[std::size_t(cell[e])] * h3;
    sum += w * eps[std::size_t(cell[e])];
    total += w;
  }
  return total > 0.0 ? sum / total : 1.0;
}

// Where a particle's pending sums are paid: the mean of its positions over the sub-steps
// they cover (the midpoint of its path: second order in the distance travelled), or its
// position when it has none.
Vec3 payment_point(const ParticleGasState& gs, const ParticleState& state, std::size_t p) {
  const double k = gs.pending_steps[p];
  return k > 0 ? Vec3(gs.pending_position.get(p) / k) : state.position.get(p);
}

void clear_pending(ParticleGasState& gs, std::size_t p) {
  gs.pending_force.set(p, Vec3::Zero());
  gs.pending_beta[p] = 0.0;
  gs.pending_position.set(p, Vec3::Zero());
  gs.pending_steps[p] = 0.0;
}

// Pays every particle's pending sums into the accumulators, each with the kernel at its
// payment point (fixed-order deposition), then zeroes them.
void pay_all(const FluidGrid& grid, const CouplingSettings& settings, const ParticleState& state,
             ParticleGasState& gs, CellStencils& stencils, CouplingAccumulator& acc,
             CouplingReport& report) {
  const std::size_t n = state.size();
  Vec3Array points;
  points.resize(n);
  for (std::size_t p = 0; p < n; ++p)
    points.set(p, payment_point(gs, state, p));
  stencils.serial_below = settings.serial_below;
  build_cell_stencils(grid, points, stencils);
  report.unresolved += stencils.unresolved;
  const DepositionReport d = deposit_force_and_coefficient(
      stencils, gs.pending_force, gs.pending_beta, 1.0, acc.S_sum, acc.B_sum);
  report.max_concurrent_groups = std::max(report.max_concurrent_groups, d.concurrent_groups);
  report.max_threads = std::max(report.max_threads, d.threads);
  // Only the resolved particles' sums reached the gas.
  for (std::size_t p = 0; p < n; ++p) {
    if (stencils.cell[p * CellStencils::width] >= 0) acc.deposited += gs.pending_force.get(p);
    clear_pending(gs, p);
  }
}

// eps_g from the particles' volumes at their current positions (clamps counted).
void deposit_gas_fraction(const FluidGrid& grid, const CouplingSettings& settings,
                          const ParticleState& state, const ParticleProperties& props,
                          CellStencils& stencils, GasVolumeFraction& vf, CouplingReport& report) {
  stencils.serial_below = settings.serial_below;
  build_cell_stencils(grid, state.position, stencils);
  const GasFractionReport r =
      gas_volume_fraction(grid, stencils, props.radius, settings.eps_floor, vf.eps_g);
  report.eps_clamped += r.clamped;
  report.min_eps_g = std::min(report.min_eps_g, r.min_unclamped);
}

// The near-wall diagnostic of a batch of evaluations (components/coupling.hpp, NearWallSeen):
// each near-wall point's seen wall-parallel speed over the wall law at its wall distance,
// with the gas wall model's u_tau at the point's own wall point (wall_model::
// gas_friction_velocity, with the law inverted for the batch at once: bitwise the scalar
// inversion, tests/test_wall_function.cpp). Integer counts: any thread order.
void count_near_wall_seen(const FluidGrid& grid, const Vec3Array& uc, double nu, const Vec3* x,
                          const GasAtPoint* at, std::size_t count, NearWallSeen& out) {
  const double y_ref = wall_model::reference_distance(grid);
  std::size_t near[gas_state_batch], m = 0;
  double speed[gas_state_batch], y_ref_of[gas_state_batch], u_tau[gas_state_batch];
  std::uint8_t running[gas_state_batch];
  for (std::size_t k = 0; k < count; ++k) {
    if (!(at[k].wall_distance > 0.0)) continue;
    const Vec3& n = at[k].wall_normal;
    speed[m] = wall_model::reference_tangential_speed(grid, uc, x[k] - at[k].wall_distance * n, n);
    y_ref_of[m] = y_ref;
    near[m++] = k;
  }
  wall_law::converged_friction_velocities(m, speed, y_ref_of, nu, u_tau, running);
  for (std::size_t j = 0; j < m; ++j) {
    const GasAtPoint& a = at[near[j]];
    const double law = wall_law::speed_at(a.wall_distance, u_tau[j], nu);
    if (!(law > 0.0)) {
      ++out.no_reference;
      continue;
    }
    const Vec3& n = a.wall_normal;
    const double ratio = (a.velocity - a.velocity.dot(n) * n).norm() / law;
    const std::size_t bin =
        std::min<std::size_t>(NearWallSeen::bins - 1, std::size_t(ratio / NearWallSeen::bin_width));
    ++out.ratio[bin];
  }
}

} // namespace

void coupling_refresh(const FluidGrid& grid, const Walls& walls, const CouplingSettings& settings,
                      const DemClock& clock, const FrozenGasField& field,
                      const ParticleState& state, const ParticleProperties& props,
                      ParticleGasState& gs, CouplingReport& report) {
  const std::size_t n = state.size();
  if (n == 0 || !walls.pipe) return;
  const bool all = coupling_refresh_step(settings, clock);
  // the near-wall diagnostic samples the last refresh of each gas interval (it costs another
  // interpolation and the law's inversion per near-wall particle; by then the gas step beside
  // it is usually done and its thread helps: docs/architecture.md, "The worker team")
  const bool sample =
      all && (clock.step - 1) % settings.substeps == settings.substeps - settings.refresh_steps;
  const bool traditional = settings.model == GasModel::traditional;
  if (all) ++report.refreshes;
  const double nu = settings.gas.viscosity / settings.gas.density;
  std::atomic<std::uint64_t> wall{0}, no_tau{0}, missing{0}, no_reference{0};
  std::array<std::atomic<std::uint64_t>, NearWallSeen::bins> seen{};
  for_each_particle_range(
      n, all ? settings.serial_below : std::size_t(-1), refresh_grain,
      [&](std::size_t b, std::size_t e) {
        InterpolationReport c;
        NearWallSeen local;
        std::int32_t cell[CellStencils::width];
        double weight[CellStencils::width];
        // the particles to evaluate, gas_state_batch at a time (gas_states_at)
        std::size_t selected[gas_state_batch];
        Vec3 x_of[gas_state_batch];
        GasAtPoint at_of[gas_state_batch];
        for (std::size_t p = b; p < e;) {
          std::size_t m = 0;
          for (; p < e && m < gas_state_batch; ++p) {
            if (!all && gs.evaluated[p]) continue;
            selected[m] = p;
            x_of[m++] = state.position.get(p);
          }
          gas_states_at(grid, *walls.pipe, field.u, field.grad_p, nu, x_of, m, at_of, c);
          if (sample) count_near_wall_seen(grid, field.uc, nu, x_of, at_of, m, local);
          for (std::size_t k = 0; k < m; ++k) {
            const std::size_t q = selected[k];
            const Vec3& x = x_of[k];
            const GasAtPoint& at = at_of[k];
            gs.gas_velocity.set(q, at.velocity);
            gs.pressure_force.set(q, pressure_gradient_force(props.radius[q], at.grad_p));
            double eps = 1.0;
            if (traditional && cell_stencil(grid, x, cell, weight))
              eps = eps_at(grid, cell, weight, field.eps_g);
            gs.eps_g[q] = eps;
            gs.evaluated[q] = 1;
          }
        }
        wall.fetch_add(c.wall_function, std::memory_order_relaxed);
        no_tau.fetch_add(c.no_friction_velocity, std::memory_order_relaxed);
        missing.fetch_add(c.no_fluid_face, std::memory_order_relaxed);
        no_reference.fetch_add(local.no_reference, std::memory_order_relaxed);
        for (std::size_t k = 0; k < NearWallSeen::bins; ++k)
          if (local.ratio[k]) seen[k].fetch_add(local.ratio[k], std::memory_order_relaxed);
      },
      settings.team);
  report.near_wall.no_reference += no_reference.load();
  for (std::size_t k = 0; k < NearWallSeen::bins; ++k)
    report.near_wall.ratio[k] += seen[k].load();
  report.wall_function += wall.load();
  report.no_friction_velocity += no_tau.load();
  report.no_fluid_face += missing.load();
}

namespace {

// One axis of the forces on m particles: on the particle drag + f_B, owed to the gas drag
// + f_B (Deposit: the simplified model) or the drag alone (traditional), as split_gas_force.
template <bool Deposit>
void force_axis(std::size_t m, const double* __restrict beta, const double* __restrict slip,
                const double* __restrict f_b, double* __restrict on_particle,
                double* __restrict owed) {
  for (std::size_t k = 0; k < m; ++k) {
    const double drag = beta[k] * slip[k], felt = drag + f_b[k];
    on_particle[k] = felt;
    owed[k] += Deposit ? felt : drag;
  }
}

void slip_axis(std::size_t m, const double* __restrict gas, const double* __restrict particle,
               double* __restrict slip) {
  for (std::size_t k = 0; k < m; ++k)
    slip[k] = gas[k] - particle[k];
}

// |u - v| as Vec3::norm gives it, (x^2 + y^2) + z^2 under the root.
void slip_speeds(std::size_t m, const double* __restrict x, const double* __restrict y,
                 const double* __restrict z, double* __restrict speed) {
  for (std::size_t k = 0; k < m; ++k)
    speed[k] = std::sqrt((x[k] * x[k] + y[k] * y[k]) + z[k] * z[k]);
}

void add_to(std::size_t m, const double* __restrict value, double* __restrict sum) {
  for (std::size_t k = 0; k < m; ++k)
    sum[k] += value[k];
}

// fluid_force's work on particles [b, b + m), m <= block: the slips and their speeds, the
// drag coefficients, then the forces and the interval's sums, a short loop per column over
// restrict parameters (GCC keeps loops over Vec3Array::get and set scalar). The same
// operations in the same order as drag_force and split_gas_force.
template <bool Deposit>
void fluid_force_block(const CouplingSettings& settings, const ParticleState& state,
                       const ParticleProperties& props, ParticleGasState& gs, FluidForces& fluid,
                       std::size_t b, std::size_t m) {
  constexpr std::size_t block = 256;
  double diameter[block], speed[block], beta_of[block], slip[3][block];
  for (int a = 0; a < 3; ++a)
    slip_axis(m, gs.gas_velocity.component(a) + b, state.velocity.component(a) + b, slip[a]);
  slip_speeds(m, slip[0], slip[1], slip[2], speed);
  for (std::size_t k = 0; k < m; ++k)
    diameter[k] = 2.0 * props.radius[b + k];
  if (settings.drag_law == DragLaw::schiller_naumann)
    schiller_naumann_coefficients(settings.gas, m, diameter, gs.eps_g.data() + b, speed, beta_of);
  else
    for (std::size_t k = 0; k < m; ++k)
      beta_of[k] =
          drag_coefficient(settings.drag_law, settings.gas, diameter[k], gs.eps_g[b + k], speed[k]);
  for (int a = 0; a < 3; ++a) {
    force_axis<Deposit>(m, beta_of, slip[a], gs.pressure_force.component(a) + b,
                        fluid.force.component(a) + b, gs.pending_force.component(a) + b);
    add_to(m, state.position.component(a) + b, gs.pending_position.component(a) + b);
  }
  add_to(m, beta_of, gs.pending_beta.data() + b);
  for (std::size_t k = 0; k < m; ++k)
    gs.pending_steps[b + k] += 1.0;
}

} // namespace

void fluid_force(const CouplingSettings& settings, const DemSettings& dem,
                 const ParticleState& state, const ParticleProperties& props, ParticleGasState& gs,
                 FluidForces& fluid, CouplingAccumulator& acc) {
  const std::size_t n = state.size();
  // The registry keeps FluidForces one row per particle, torque zero (the gas exerts none
  // on a sphere here): only the force is written.
  if (fluid.force.size() != n) fluid.reset(n);
  const bool simplified = settings.model != GasModel::traditional; // split_gas_force's split
  for_each_range(
      dem.parallel, n,
      [&](std::size_t b, std::size_t e) {
        // Over blocks, so that all but Schiller-Naumann's pow vectorises (docs/coupling.md).
        constexpr std::size_t block = 256;
        for (std::size_t b0 = b; b0 < e; b0 += block) {
          const std::size_t m = std::min(block, e - b0);
          if (simplified)
            fluid_force_block<true>(settings, state, props, gs, fluid, b0, m);
          else
            fluid_force_block<false>(settings, state, props, gs, fluid, b0, m);
        }
      },
      1, LoopCost::compute);                          // the drag law (pow, sqrt) per particle
  Vec3 felt = Vec3::Zero(), felt_drag = Vec3::Zero(); // slot order, any thread count
  for (std::size_t p = 0; p < n; ++p) {
    const Vec3 f = fluid.force.get(p);
    felt += f;
    felt_drag += f - gs.pressure_force.get(p);
  }
  acc.felt += felt;
  acc.felt_drag += felt_drag;
}

void coupling_pay_leaving(const FluidGrid& grid, const Walls& walls, const ParticleState& state,
                          const WallContacts& wall_contacts, ParticleGasState& gs,
                          CouplingAccumulator& acc, CouplingReport& report) {
  if (!walls.pipe || state.size() == 0) return;
  // outlet_removal's reasons (its screen, then the exact test for the few that pass): serial
  // and allocation-free, in slot order.
  const PipeSystem& pipe = *walls.pipe;
  const std::size_t n = state.size();
  std::int32_t cell[CellStencils::width];
  double weight[CellStencils::width];
  auto pay = [&](std::size_t p) {
    ++report.leaving_deposits;
    if (!cell_stencil(grid, payment_point(gs, state, p), cell, weight)) {
      ++report.unresolved; // past the grid's fluid cells: nothing to receive it
      return;
    }
    const Vec3 f = gs.pending_force.get(p);
    const double beta = gs.pending_beta[p];
    for (std::size_t e = 0; e < CellStencils::width && cell[e] >= 0; ++e) {
      const std::size_t c = std::size_t(cell[e]);
      acc.S_sum.x[c] += weight[e] * f.x();
      acc.S_sum.y[c] += weight[e] * f.y();
      acc.S_sum.z[c] += weight[e] * f.z();
      acc.B_sum[c] += weight[e] * beta;
    }
    acc.deposited += f;
    clear_pending(gs, p);
  };
  constexpr std::size_t chunk = 512;
  char leaving[chunk];
  for (std::size_t b = 0; b < n; b += chunk) {
    const std::size_t e = std::min(n, b + chunk);
    leaving_reasons_of_range(pipe, state, wall_contacts, b, e, leaving);
    for_each_flagged(leaving, 0, e - b, [&](std::size_t k) { pay(b + k); });
  }
}

void coupling_close_interval(const FluidGrid& grid, const CouplingSettings& settings,
                             const DemClock& clock, const FrozenGasField& field,
                             const ParticleCounts& counts, const ParticleState& state,
                             const ParticleProperties& props, ParticleGasState& gs,
                             CellStencils& stencils, CouplingAccumulator& acc,
                             GasMomentumSource& source, GasDragCoefficient& drag,
                             GasVolumeFraction& vf, CouplingReport& report) {
  pay_all(grid, settings, state, gs, stencils, acc, report);
  const double inv = 1.0 / double(settings.substeps);
  const std::size_t cells = grid.n_cells;
  source.S.resize(cells);
  source.interval_end = clock.time;
  drag.B.resize(cells);
  drag.reference_u = field.u; // the velocity this interval's reaction was evaluated at
  Vec3 exchange = Vec3::Zero();
  const double h3 = grid.h * grid.h * grid.h;
  for (std::size_t c = 0; c < cells; ++c) {
    const Vec3 s = inv * acc.S_sum.get(c);
    source.S.set(c, s);
    drag.B[c] = inv * acc.B_sum[c];
    if (c < grid.n_fluid) exchange += (grid.volume_fraction[c] * h3) * s;
  }
  report.time.push_back(clock.time);
  report.particles.push_back(double(state.size()));
  report.exchange.push_back(exchange);
  report.particle_force.push_back(inv * acc.deposited);
  report.felt_force.push_back(inv * acc.felt);
  report.felt_drag.push_back(inv * acc.felt_drag);
  report.removed_outlet.push_back(double(counts.removed_outlet));
  report.inserted.push_back(double(counts.inserted));
  acc.S_sum.assign(cells);
  std::fill(acc.B_sum.begin(), acc.B_sum.end(), 0.0);
  acc.deposited = acc.felt = acc.felt_drag = Vec3::Zero();
  if (settings.model == GasModel::traditional) // at the interval's end: current positions
    deposit_gas_fraction(grid, settings, state, props, stencils, vf, report);
}

void coupling_freeze_gas_field(const FluidGrid& grid, const GasClock& clock,
                               const GasSolverSettings& gas, const GasVelocity& velocity,
                               const GasCellVelocity& centre, const GasPressure& pressure,
                               const GasVolumeFraction& vf, FrozenGasField& field) {
  field.u = velocity.u;
  field.uc = centre.uc;
  face_pressure_gradient(grid, pressure.p, field.grad_p);
  field.eps_g = vf.eps_g;
  field.time = double(clock.step) * gas.dt;
}

void coupling_initial_state(const FluidGrid& grid, const CouplingSettings& settings,
                            const ParticleState& state, const ParticleProperties& props,
                            CellStencils& stencils, CouplingAccumulator& acc,
                            GasDragCoefficient& drag, GasVolumeFraction& vf,
                            CouplingReport& report) {
  acc.S_sum.assign(grid.n_cells);
  acc.B_sum.assign(grid.n_cells, 0.0);
  acc.deposited = Vec3::Zero();
  drag.B.assign(grid.n_cells, 0.0);
  if (settings.model != GasModel::traditional || state.size() == 0) return;
  deposit_gas_fraction(grid, settings, state, props, stencils, vf, report);
  std::copy(vf.eps_g.begin(), vf.eps_g.end(), vf.eps_g_prev.begin());
}

} // namespace elbow
