// SPDX-License-Identifier: MIT
#include "engine/scene/scene_builder.hpp"
#include "components/particle_rows.hpp"
#include "engine/scene/scene_sections.hpp"
#include <filesystem>
#include <fmt/format.h>

namespace elbow {

namespace {

// What the DEM and its check need to know about the scene, once its parts are built.
void describe_contents(const Params& p, const SceneParams& sp, const World& world,
                       SceneInfo& info) {
  const auto& state = world.get<ParticleState>();
  info.wall_contacts = world.get<Walls>().count() > 0;
  info.inlet = world.get<Inlet>().enabled;
  info.pair_contacts = sp.dem.pair_contacts && (state.size() >= 2 || info.inlet);
  info.dem = state.size() > 0 || info.inlet;
  if (!info.dem && !info.gas) // an empty particle file (scene rules cover the rest)
    p.fail("particles.file", "nothing to simulate: the file holds no particles");
}

// dem.contact_model: the linear law's stiffness is set at the expected impact speed
// (systems/linear_spring_dashpot.hpp).
void build_contact_law(const Params& p, const SceneParams& sp, World& world,
                       const SceneInfo& info) {
  const ContactModel law = contact_model_named(sp.dem.contact_model);
  if (law == ContactModel::hertz_mindlin) return;
  if (!(info.impact_speed > 0))
    p.fail("dem.contact_model",
           "linear_spring_dashpot needs an impact speed for its stiffness and none can be "
           "inferred (no initial speed, inlet or gas): set check.impact_speed");
  world.get<MaterialTable>().build_pairs(law, info.impact_speed);
}

} // namespace

// The order of the sections is that of their checks: the first problem found is reported.
BuiltScene build_scene(const Params& p, World& world, WorkTeam& team) {
  const SceneParams sp = typed_parameters(p);
  BuiltScene built;
  SceneInfo& info = built.info;
  info.file = p.file();
  info.name = sp.scene.name;
  if (info.name.empty()) info.name = std::filesystem::path(p.file()).stem().string();
  info.duration = sp.scene.duration;
  info.snapshot_interval = sp.output.snapshot_interval;
  info.monitor = sp.output.monitor;

  auto& settings = world.get<DemSettings>();
  settings.dt = sp.dem.dt;
  settings.gravity = sp.scene.gravity;
  settings.overlap_warning = sp.dem.overlap_warning;
  const MaterialIds ids = build_materials(sp, world);
  build_planes(sp, world, ids.wall);
  build_pipe(p, sp, world, ids.wall);
  build_inlet(p, sp, world, ids.particle);
  build_probes(p, sp, world);
  const double initial_speed = build_particles(p, sp, world, ids.particle);
  build_gas(p, sp, world, info, built.gas_cfl);
  auto& inlet = world.get<Inlet>();
  inlet.next_id = world.get<ParticleState>().size();
  for (std::uint64_t id : world.get<ParticleProperties>().id)
    inlet.next_id = std::max(inlet.next_id, id + 1);
  set_impact_speed(sp, world, info, initial_speed);
  build_contact_law(p, sp, world, info);
  describe_contents(p, sp, world, info);
  build_coupling(sp, world, info, team);
  build_dem_settings(sp, world, info);
  build_impact_monitor(p, sp, world);
  build_wear(sp, world, info.dem);
  if (info.dem) built.timestep = check_scene_timestep(p, sp, world, info, ids);
  fit_particle_rows(ParticleRows::from(world)); // every per-particle component, one row each
  return built;
}

// The largest expected impact speed: check.impact_speed if given, else the largest of the
// initial particle speeds, the inlet velocity and, with gas, the normal impact speed of the
// gas-carried particles (gas_impact_fraction x the bulk inlet velocity,
// engine/scene/timestep_check.hpp).
void set_impact_speed(const SceneParams& sp, const World& world, SceneInfo& info,
                      double initial_speed) {
  if (sp.check.impact_speed > 0) {
    info.impact_speed = sp.check.impact_speed;
    info.impact_source = "check.impact_speed";
    return;
  }
  info.impact_speed = initial_speed;
  info.impact_source = "largest initial particle speed";
  const auto& inlet = world.get<Inlet>();
  if (inlet.enabled && inlet.velocity > info.impact_speed) {
    info.impact_speed = inlet.velocity;
    info.impact_source = "inlet.velocity";
  }
  const double gas = gas_impact_fraction * world.get<GasSolverSettings>().inlet_velocity;
  if (info.gas && gas > info.impact_speed) {
    info.impact_speed = gas;
    info.impact_source = fmt::format("{:g} x gas.inlet_velocity: the normal impact speed of the "
                                     "gas-carried particles in the shipped bends",
                                     gas_impact_fraction);
  }
}

// The DEM time step against the smallest particle's contact (`elbow check`); refused when
// unstable unless dem.allow_unstable.
TimestepReport check_scene_timestep(const Params& p, const SceneParams& sp, const World& world,
                                    const SceneInfo& info, const MaterialIds& ids) {
  const auto& props = world.get<ParticleProperties>();
  const auto& inlet = world.get<Inlet>();
  const auto& materials = world.get<MaterialTable>();
  const auto& settings = world.get<DemSettings>();
  // the smallest particle: the stiffest contact per mass (an inlet's smallest size class)
  const double inlet_r_min = inlet.sizes.classes() ? 0.5 * smallest_diameter(inlet.sizes) : 0.0;
  double r_min = props.radius.empty() ? inlet_r_min : props.radius[0];
  for (double r : props.radius)
    r_min = std::min(r_min, r);
  if (inlet.enabled) r_min = std::min(r_min, inlet_r_min);
  TimestepCheckInput check;
  check.dt = settings.dt;
  check.radius = r_min;
  check.particle = materials.materials[ids.particle];
  check.wall = materials.materials[ids.wall];
  check.walls = info.wall_contacts;
  check.pairs = info.pair_contacts;
  check.impact_speed = info.impact_speed;
  check.impact_source = info.impact_source;
  check.overlap_limit = settings.overlap_warning;
  check.model = materials.pairs.front().model;
  TimestepReport report = check_timestep(check);
  if (report.verdict == "unstable" && !sp.dem.allow_unstable)
    p.fail("dem.dt", fmt::format("{:g} s is unstable ({}); use dem.dt <= {:.3g} s, or set "
                                 "dem.allow_unstable = true to run anyway",
                                 settings.dt, report.reason, report.recommended_dt));
  return report;
}

} // namespace elbow
