// SPDX-License-Identifier: MIT
// Particle inlet and particle bookkeeping.
#pragma once
#include "components/fields.hpp"
#include "components/size_distribution.hpp"
#include "components/vec3.hpp"
#include <cstdint>
#include <random>

namespace elbow {

// Insertion over the pipe's inlet face at a solids mass flux (Du et al. 2015, Table 5), of
// one size or of a size distribution: each class is owed its mass fraction of the flux.
struct Inlet {
  bool enabled = false;
  double mass_flux = 0;                    // G_s, kg/(m^2 s)
  SizeDistribution sizes;                  // one class for a single size
  double velocity = 0;                     // m/s along the inlet axis
  double start_time = 0, end_time = 1e300; // s
  std::uint16_t material = 0;
  double density = 0;
  std::mt19937_64 rng{1};                  // seeded from scene.seed
  std::vector<double> class_mass_owed;     // kg requested but not yet inserted, per class
  std::vector<double> class_next_diameter; // m, the next particle of each class
  std::vector<double> class_inserted_mass; // kg inserted, per class
  std::uint64_t next_id = 0;
  std::uint64_t placement_retries = 0; // failed draws (overlap), retried
  std::uint64_t deferred_steps = 0;    // steps where a particle had to wait
  static constexpr std::string_view component_name = "Inlet";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("rng", &Inlet::rng),
                      field("class_mass_owed", &Inlet::class_mass_owed),
                      field("class_next_diameter", &Inlet::class_next_diameter),
                      field("class_inserted_mass", &Inlet::class_inserted_mass),
                      field("next_id", &Inlet::next_id),
                      field("placement_retries", &Inlet::placement_retries),
                      field("deferred_steps", &Inlet::deferred_steps)};
  }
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
  static constexpr std::string_view component_name = "ParticleCounts";
  static constexpr Persistence persistence = Persistence::state;
  static constexpr auto fields() {
    return std::tuple{field("inserted", &ParticleCounts::inserted),
                      field("inserted_mass", &ParticleCounts::inserted_mass),
                      field("removed_outlet", &ParticleCounts::removed_outlet),
                      field("removed_inlet", &ParticleCounts::removed_inlet),
                      field("escaped", &ParticleCounts::escaped),
                      field("insertion_time", &ParticleCounts::insertion_time),
                      field("residence_sum", &ParticleCounts::residence_sum),
                      field("residence_sum_sq", &ParticleCounts::residence_sum_sq),
                      field("residence_max", &ParticleCounts::residence_max)};
  }
};

} // namespace elbow
