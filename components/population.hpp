// SPDX-License-Identifier: MIT
// Particle inlet and particle bookkeeping.
#pragma once
#include "components/vec3.hpp"
#include <cstdint>
#include <random>

namespace elbow {

// Insertion over the pipe's inlet face at a solids mass flux (Du et al. 2015, Table 5).
struct Inlet {
  bool enabled = false;
  double mass_flux = 0;                    // G_s, kg/(m^2 s)
  double particle_radius = 0;              // m
  double velocity = 0;                     // m/s along the inlet axis
  double start_time = 0, end_time = 1e300; // s
  std::uint16_t material = 0;
  double density = 0;
  std::mt19937_64 rng{1}; // seeded from scene.seed
  double mass_owed = 0;   // kg requested but not yet inserted
  std::uint64_t next_id = 0;
  std::uint64_t placement_retries = 0; // failed draws (overlap), retried
  std::uint64_t deferred_steps = 0;    // steps where a particle had to wait
};

struct ParticleCounts {
  std::uint64_t inserted = 0;
  double inserted_mass = 0; // kg
  std::uint64_t removed_outlet = 0;
  std::uint64_t removed_inlet = 0; // fell back out of the open inlet face
  std::uint64_t escaped = 0;       // outside the pipe by more than a radius (removed)
  double insertion_time = 0;       // s during which the inlet was open
  // Residence time (insertion to the outlet face) of the particles that left by the outlet.
  double residence_sum = 0, residence_sum_sq = 0, residence_max = 0; // s, s^2, s
};

} // namespace elbow
