// SPDX-License-Identifier: MIT
// Gas-particle coupling components (docs/coupling.md): the settings, the gas
// state each particle carries between refreshes, the interval accumulators of the
// momentum sink, and the run-long coupling report. Plain data.
#pragma once
#include "components/fields.hpp"
#include "components/gas_settings.hpp"
#include "components/vec3.hpp"
#include <array>
#include <cstdint>
#include <vector>

namespace elbow {

class WorkTeam; // systems/work_team.hpp

enum class DragLaw : std::uint8_t {
  schiller_naumann, // C_D of docs/coupling.md with the 0.44 plateau above Re = 1000
  di_felice,        // Di Felice (1994): Dallavalle C_D times the voidage function eps^(2-chi)
};

struct GasProperties {
  double density = 1.225;    // rho_g, kg/m^3
  double viscosity = 1.8e-5; // mu_g, Pa s
};

// Scene keys coupling.* and what the engine derives for them.
struct CouplingSettings {
  bool enabled = false; // a scene with gas and particles
  GasModel model = GasModel::simplified;
  DragLaw drag_law = DragLaw::schiller_naumann;
  GasProperties gas;
  double eps_floor = 0.3;           // traditional model: eps_g >= this (clamps counted)
  std::uint64_t refresh_steps = 10; // DEM sub-steps between gas-state evaluations
  std::uint64_t substeps = 100;     // DEM steps per gas step
  std::size_t serial_below = 256;   // particles: fewer refresh serially
  WorkTeam* team = nullptr;         // the DEM sub-steps' team (systems/work_team.hpp), or oneTBB
  // The gas step to t_k+1 runs beside the DEM sub-steps of [t_k, t_k+1] (on another core),
  // with the particle reaction of [t_k-1, t_k]: a lag of one gas step (docs/coupling.md).
  bool overlap = false;
  static constexpr std::string_view component_name = "CouplingSettings";
  static constexpr Persistence persistence = Persistence::scene;
};

// One row per particle (registered in components/particle_rows.hpp). The gas state at the
// particle, evaluated every refresh_steps DEM steps on the frozen gas field, and the
// particle's reaction summed over the sub-steps since its last deposit into the gas.
struct ParticleGasState {
  Vec3Array gas_velocity;              // u at the particle, m/s
  Vec3Array pressure_force;            // f_B = -V_p grad p, N
  std::vector<double> eps_g;           // gas fraction at the particle (1: simplified model)
  Vec3Array pending_force;             // sum over sub-steps of the force owed to the gas, N
  std::vector<double> pending_beta;    // sum over sub-steps of the drag coefficient, kg/s
  Vec3Array pending_position;          // sum over the same sub-steps of the position, m
  std::vector<double> pending_steps;   // the number of those sub-steps
  std::vector<std::uint8_t> evaluated; // 0: a new row with no gas state yet
  static constexpr std::string_view component_name = "ParticleGasState";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{column("gas_velocity", &ParticleGasState::gas_velocity, 1, 0.0),
                      column("pressure_force", &ParticleGasState::pressure_force, 1, 0.0),
                      column("eps_g", &ParticleGasState::eps_g, 1, 1.0),
                      column("pending_force", &ParticleGasState::pending_force, 1, 0.0),
                      column("pending_beta", &ParticleGasState::pending_beta, 1, 0.0),
                      column("pending_position", &ParticleGasState::pending_position, 1, 0.0),
                      column("pending_steps", &ParticleGasState::pending_steps, 1, 0.0),
                      column("evaluated", &ParticleGasState::evaluated, 1, std::uint8_t(0))};
  }
};

// The momentum sink and drag coefficient summed over the sub-steps of the current gas
// interval (divided by the sub-step count when the interval closes), and the total force
// deposited into them, in deposit order.
struct CouplingAccumulator {
  Vec3Array S_sum;               // N/m^3 x sub-steps, per cell
  std::vector<double> B_sum;     // kg/(m^3 s) x sub-steps, per cell
  Vec3 deposited = Vec3::Zero(); // sum of every deposited particle force x sub-steps, N
  // What the particles felt, summed over the sub-steps in slot order (an independent
  // check of the bookkeeping): the whole gas force, and its drag part.
  Vec3 felt = Vec3::Zero();
  Vec3 felt_drag = Vec3::Zero();
  static constexpr std::string_view component_name = "CouplingAccumulator";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("S_sum", &CouplingAccumulator::S_sum),
                      field("B_sum", &CouplingAccumulator::B_sum),
                      field("deposited", &CouplingAccumulator::deposited),
                      field("felt", &CouplingAccumulator::felt),
                      field("felt_drag", &CouplingAccumulator::felt_drag)};
  }
};

// The gas field the DEM sub-steps of one interval see, frozen at the interval's start
// (docs/coupling.md, time contract): a copy, so the gas step may advance the live fields
// meanwhile (overlap).
struct FrozenGasField {
  Vec3Array u;               // face velocities, m/s
  Vec3Array uc;              // cell-centre velocities (the wall model's reference), m/s
  Vec3Array grad_p;          // (p_c - p_m) / h on the usable faces, Pa/m (for f_B)
  std::vector<double> eps_g; // cell gas volume fraction (traditional model)
  double time = 0;           // s, the field's time
  static constexpr std::string_view component_name = "FrozenGasField";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("u", &FrozenGasField::u), field("uc", &FrozenGasField::uc),
                      field("grad_p", &FrozenGasField::grad_p),
                      field("eps_g", &FrozenGasField::eps_g), field("time", &FrozenGasField::time)};
  }
};

// What the particles within one cell of the wall see, against the gas's wall model at their
// own wall point (docs/outputs.md, "near_wall"): the seen wall-parallel gas speed over the
// law of the wall at the particle's wall distance, for the u_tau the gas model takes there.
// Counted at the first gas-state evaluation of each gas interval, in bins of 0.1 from 0 to 2
// (the last bin: 2 and above).
struct NearWallSeen {
  static constexpr std::size_t bins = 21;
  static constexpr double bin_width = 0.1;
  std::array<std::uint64_t, bins> ratio{}; // evaluations per bin of seen / wall law
  std::uint64_t no_reference = 0;          // no whole cell in reach of the reference point
  static constexpr auto fields() {
    return std::tuple{field("ratio", &NearWallSeen::ratio),
                      field("no_reference", &NearWallSeen::no_reference)};
  }
};

// Run-long coupling counters and the per-gas-step history the summary's steady-state
// checks read.
struct CouplingReport {
  std::uint64_t refreshes = 0;            // gas-state evaluations of all particles
  std::uint64_t wall_function = 0;        // particle evaluations given the wall-law profile
  std::uint64_t no_friction_velocity = 0; // near the wall with no u_tau in reach
  std::uint64_t no_fluid_face = 0;        // components with no usable face in reach
  std::uint64_t unresolved = 0;           // deposits of particles touching no fluid cell
  std::uint64_t eps_clamped = 0;          // cell-steps raised to the eps_g floor
  double min_eps_g = 1.0;                 // smallest eps_g before clamping
  std::uint64_t leaving_deposits = 0;     // particles that paid their pending force on leaving
  std::size_t max_concurrent_groups = 0;  // most groups one deposition ran at once
  std::size_t max_threads = 0;            // most threads one deposition ran on (1: serial)
  NearWallSeen near_wall;                 // seen gas speed against the wall law
  // per closed interval
  std::vector<double> time;           // s, end of the interval
  std::vector<double> particles;      // in the pipe at its end
  std::vector<Vec3> exchange;         // sum_c V_c S_c, N (what the gas receives: minus this)
  std::vector<Vec3> particle_force;   // mean over the sub-steps of the deposited forces, N
  std::vector<Vec3> felt_force;       // mean over the sub-steps of sum_p f_p (drag + f_B), N
  std::vector<Vec3> felt_drag;        // the same, drag only, N
  std::vector<double> removed_outlet; // particles removed at the outlet so far
  std::vector<double> inserted;       // particles inserted so far
  static constexpr std::string_view component_name = "CouplingReport";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("refreshes", &CouplingReport::refreshes),
                      field("wall_function", &CouplingReport::wall_function),
                      field("no_friction_velocity", &CouplingReport::no_friction_velocity),
                      field("no_fluid_face", &CouplingReport::no_fluid_face),
                      field("unresolved", &CouplingReport::unresolved),
                      field("eps_clamped", &CouplingReport::eps_clamped),
                      field("min_eps_g", &CouplingReport::min_eps_g),
                      field("leaving_deposits", &CouplingReport::leaving_deposits),
                      field("near_wall", &CouplingReport::near_wall),
                      field("time", &CouplingReport::time),
                      field("particles", &CouplingReport::particles),
                      field("exchange", &CouplingReport::exchange),
                      field("particle_force", &CouplingReport::particle_force),
                      field("felt_force", &CouplingReport::felt_force),
                      field("felt_drag", &CouplingReport::felt_drag),
                      field("removed_outlet", &CouplingReport::removed_outlet),
                      field("inserted", &CouplingReport::inserted)};
  }
  // The restart check (engine/io/hdf5_archive.hpp): one history entry per gas step.
  static std::string restored_problem(const CouplingReport& r) {
    const std::size_t n = r.time.size();
    const bool same = r.particles.size() == n && r.exchange.size() == n &&
                      r.particle_force.size() == n && r.felt_force.size() == n &&
                      r.felt_drag.size() == n && r.removed_outlet.size() == n &&
                      r.inserted.size() == n;
    return same ? "" : "histories of different lengths";
  }
};

} // namespace elbow
