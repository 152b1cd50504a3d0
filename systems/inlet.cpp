// SPDX-License-Identifier: MIT
#include "systems/inlet.hpp"
#include <cmath>
#include <numbers>

namespace elbow {

void inlet_insertion(const Walls& walls, const DemSettings& settings, const DemClock& clock,
                     Inlet& inlet, ParticleRows rows, ParticleCounts& counts) {
  if (!inlet.enabled || !walls.pipe) return;
  const ParticleState& state = rows.get<ParticleState>();
  const ParticleProperties& props = rows.get<ParticleProperties>();
  const double t = clock.time;
  if (t <= inlet.start_time || t - settings.dt >= inlet.end_time) return;
  const PipeSystem& pipe = *walls.pipe;
  const double area = std::numbers::pi * pipe.radius * pipe.radius;
  const double flux_mass = inlet.mass_flux * area * settings.dt;
  const std::size_t classes = inlet.sizes.classes();
  for (std::size_t c = 0; c < classes; ++c)
    inlet.class_mass_owed[c] += inlet.sizes.mass_fraction[c] * flux_mass;
  counts.insertion_time += settings.dt;

  // A frame of the inlet face.
  const Vec3 axis = pipe.inlet_axis;
  const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 e1 = axis.cross(helper).normalized();
  const Vec3 e2 = axis.cross(e1);
  const double depth = inlet.velocity * settings.dt;
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  // Each class in turn, while it is owed a whole particle of its next diameter.
  bool waited = false;
  for (std::size_t c = 0; c < classes && !waited; ++c) {
    for (;;) {
      const double r = 0.5 * inlet.class_next_diameter[c];
      const double mass = inlet.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      if (inlet.class_mass_owed[c] < mass) break;
      const double disc = pipe.radius - r * 1.001; // centres keep the particle clear of the wall
      bool placed = false;
      for (int attempt = 0; attempt < 32 && !placed; ++attempt) {
        const double rho = disc * std::sqrt(unit(inlet.rng));
        const double phi = 2.0 * std::numbers::pi * unit(inlet.rng);
        const double s = r + depth * unit(inlet.rng);
        const Vec3 x =
            pipe.inlet_point + s * axis + rho * (std::cos(phi) * e1 + std::sin(phi) * e2);
        bool clear = true;
        // Only particles near the inlet face can touch the new one.
        for (std::size_t q = 0; q < state.size() && clear; ++q) {
          const Vec3 d = state.position.get(q) - x;
          const double reach = r + props.radius[q];
          clear = d.squaredNorm() >= reach * reach;
        }
        if (!clear) {
          ++inlet.placement_retries;
          continue;
        }
        append_particle(rows, inlet.next_id++, x, inlet.velocity * axis, Vec3::Zero(), r,
                        inlet.density, inlet.material);
        rows.get<ParticleProperties>().birth_time.back() = t;
        placed = true;
      }
      if (!placed) {
        waited = true;
        break;
      }
      inlet.class_mass_owed[c] -= mass;
      inlet.class_inserted_mass[c] += mass;
      ++counts.inserted;
      counts.inserted_mass += mass;
      inlet.class_next_diameter[c] = draw_class_diameter(inlet.sizes, c, inlet.rng);
    }
  }
  inlet.deferred_steps += waited;
}

} // namespace elbow
