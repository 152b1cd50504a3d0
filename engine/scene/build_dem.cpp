// SPDX-License-Identifier: MIT
// The scene builder's DEM sections: materials, plane walls, the particles given in the
// scene or in a particle file, the monitored particle, the DEM settings.
#include "components/particle_rows.hpp"
#include "engine/scene/particle_file.hpp"
#include "engine/scene/particle_fit.hpp"
#include "engine/scene/scene_sections.hpp"
#include <filesystem>
#include <fmt/format.h>

namespace elbow {

namespace {

Material material_from(const MaterialSection& s, const std::string& name) {
  Material m;
  m.name = name;
  m.density = s.density;
  m.shear_modulus = s.shear_modulus;
  m.poisson = s.poisson;
  m.restitution = s.restitution;
  m.friction = s.friction;
  m.rolling_friction = s.rolling_friction;
  return m;
}

// The [[particle]] list, each checked against the pipe; returns the largest speed.
double build_listed_particles(const Params& p, const SceneParams& sp, World& world,
                              std::uint16_t material) {
  auto& state = world.get<ParticleState>();
  auto& props = world.get<ParticleProperties>();
  const double density = world.get<MaterialTable>().materials[material].density;
  const auto& pipe = world.get<Walls>().pipe;
  const double overlap_warning = world.get<DemSettings>().overlap_warning;
  double max_speed = 0;
  for (std::size_t k = 0; k < sp.particle.size(); ++k) {
    const ParticleEntry& e = sp.particle[k];
    if (pipe) {
      const FitProblem why = particle_fit_problem(*pipe, e.position, e.radius, overlap_warning);
      if (!why.message.empty())
        p.fail(Params::element("particle", k, why.radius ? "radius" : "position"), why.message);
    }
    append_particle(state, props, k, e.position, e.velocity, e.angular_velocity, e.radius, density,
                    material);
    max_speed = std::max(max_speed, e.velocity.norm());
  }
  return max_speed;
}

// particles.file (relative to the scene's folder), each particle checked against the pipe;
// returns the largest speed.
double build_file_particles(const Params& p, const SceneParams& sp, World& world,
                            std::uint16_t material) {
  if (!sp.particles.file) return 0;
  auto& state = world.get<ParticleState>();
  auto& props = world.get<ParticleProperties>();
  const double density = world.get<MaterialTable>().materials[material].density;
  const auto& pipe = world.get<Walls>().pipe;
  const double overlap_warning = world.get<DemSettings>().overlap_warning;
  const std::filesystem::path scene_dir = std::filesystem::path(p.file()).parent_path();
  std::filesystem::path file = *sp.particles.file;
  if (file.is_relative()) file = scene_dir / file;
  const std::size_t explicit_count = state.size();
  double max_speed = 0;
  for (const auto& q : read_particle_file(file.string())) {
    const FitProblem why =
        pipe ? particle_fit_problem(*pipe, q.position, q.radius, overlap_warning) : FitProblem{};
    if (!why.message.empty())
      throw InputError(q.line > 0
                           ? fmt::format("{}:{}: {}: {}", file.string(), q.line,
                                         why.radius ? "radius" : "x, y, z", why.message)
                           : fmt::format("{}: particle {}: {}", file.string(), q.id, why.message));
    append_particle(state, props, explicit_count + q.id, q.position, q.velocity, q.angular_velocity,
                    q.radius, density, material);
    max_speed = std::max(max_speed, q.velocity.norm());
  }
  return max_speed;
}

} // namespace

MaterialIds build_materials(const SceneParams& sp, World& world) {
  auto& materials = world.get<MaterialTable>();
  MaterialIds ids;
  ids.particle = materials.add(material_from(sp.particle_material, "particle"));
  ids.wall = materials.add(material_from(sp.wall_material, "wall"));
  materials.build_pairs();
  return ids;
}

void build_planes(const SceneParams& sp, World& world, std::uint16_t wall_material) {
  auto& walls = world.get<Walls>();
  for (std::size_t w = 0; w < sp.wall.size(); ++w) {
    Plane plane;
    plane.point = sp.wall[w].point;
    plane.normal = sp.wall[w].normal.normalized();
    plane.material = wall_material;
    plane.name = sp.wall[w].name;
    if (plane.name.empty()) plane.name = fmt::format("wall[{}]", w);
    walls.planes.push_back(plane);
  }
}

double build_particles(const Params& p, const SceneParams& sp, World& world,
                       std::uint16_t particle_material) {
  const double listed = build_listed_particles(p, sp, world, particle_material);
  return std::max(listed, build_file_particles(p, sp, world, particle_material));
}

void build_impact_monitor(const Params& p, const SceneParams& sp, World& world) {
  const auto& state = world.get<ParticleState>();
  auto& monitor = world.get<ImpactMonitor>();
  monitor.enabled = sp.output.monitor;
  if (monitor.enabled && state.size() == 0) // an empty particle file
    p.fail("output.monitor", "needs at least one [[particle]] to follow");
  if (!monitor.enabled) return;
  monitor.last_velocity = state.velocity.get(0);
  monitor.initial_speed = monitor.last_velocity.norm();
  monitor.plane_enabled = sp.output.monitor_plane_point.has_value(); // with its normal (rule)
  if (monitor.plane_enabled) {
    monitor.plane_point = *sp.output.monitor_plane_point;
    monitor.plane_normal = sp.output.monitor_plane_normal->normalized();
  }
}

void build_dem_settings(const SceneParams& sp, World& world, const SceneInfo& info) {
  auto& settings = world.get<DemSettings>();
  settings.skin_ratio = sp.dem.skin_ratio;
  settings.skin_steps = std::uint64_t(sp.dem.skin_steps);
  settings.reorder_interval = std::uint64_t(sp.dem.reorder_interval);
  settings.parallel.serial_below = std::size_t(sp.dem.serial_below);
  settings.parallel.grain = std::size_t(sp.dem.parallel_grain);
  settings.parallel.team = world.get<CouplingSettings>().team;
  settings.runaway_speed = std::max(100.0, 10.0 * info.impact_speed);
  bool elastic = true;
  for (const Material& m : world.get<MaterialTable>().materials)
    elastic = elastic && m.restitution == 1.0;
  settings.closed_elastic = elastic && !world.get<Walls>().pipe && !info.gas && !info.inlet;
}

} // namespace elbow
