// SPDX-License-Identifier: MIT
#include "engine/run/simulation.hpp"
#include "engine/core/gas_stage.hpp"
#include "engine/io/gas_io.hpp"
#include "engine/io/pipe_surface.hpp"
#include "engine/io/probe_output.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "engine/run/interrupt.hpp"
#include "engine/run/progress.hpp"
#include "engine/run/restart.hpp"
#include "engine/run/summary.hpp"
#include "engine/scene/bend_turn_check.hpp"
#include "engine/scene/particle_file.hpp"
#include "engine/scene/particle_fit.hpp"
#include "engine/scene/restart_match.hpp"
#include "systems/broadphase.hpp"
#include "systems/coupling/coupling_systems.hpp"
#include "systems/impact_monitor.hpp"
#include "systems/inlet.hpp"
#include "systems/integrator.hpp"
#include "systems/outlet.hpp"
#include "systems/pair_contact.hpp"
#include "systems/probes.hpp"
#include "systems/reorder.hpp"
#include "systems/stability_guard.hpp"
#include "systems/wall_contact.hpp"
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <numbers>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

namespace elbow {

namespace {

Material material_from(const Params& p, const std::string& prefix, const std::string& name) {
  Material m;
  m.name = name;
  m.density = p.real(prefix + ".density");
  m.shear_modulus = p.real(prefix + ".shear_modulus");
  m.poisson = p.real(prefix + ".poisson");
  m.restitution = p.real(prefix + ".restitution");
  m.friction = p.real(prefix + ".friction");
  m.rolling_friction = p.real(prefix + ".rolling_friction");
  return m;
}

} // namespace

Simulation::Simulation(const Params& params) {
  build_world(params);
  build_stages();
  resolved_config_ = params.resolved_toml();
  restart_config_ = restart_config(params);
  restart_overrides_ = given_overrides(params);
}

std::uint64_t Simulation::ticks_done() const {
  const auto& clock = world_.get<SimClock>();
  return info_.gas ? clock.gas_step : clock.step;
}

void Simulation::restore(World&& world, bool set_up) {
  world_ = std::move(world); // element-wise: the stages' component references stay valid
  set_up_ = set_up;
}

void Simulation::build_world(const Params& p) {
  info_.file = p.file();
  info_.name = p.text("scene.name");
  if (info_.name.empty()) info_.name = std::filesystem::path(p.file()).stem().string();
  info_.duration = p.real("scene.duration");
  info_.snapshot_interval = p.real("output.snapshot_interval");
  info_.monitor = p.boolean("output.monitor");

  auto& settings = world_.get<DemSettings>();
  settings.dt = p.real("dem.dt");
  settings.gravity = p.vec3("scene.gravity");
  settings.overlap_warning = p.real("dem.overlap_warning");

  auto& materials = world_.get<MaterialTable>();
  const std::uint16_t particle_material =
      materials.add(material_from(p, "material.particle", "particle"));
  const std::uint16_t wall_material = materials.add(material_from(p, "material.wall", "wall"));
  materials.build_pairs();

  auto& walls = world_.get<Walls>();
  for (std::size_t w = 0; w < p.count("wall"); ++w) {
    Plane plane;
    plane.point = p.vec3(Params::element("wall", w, "point"));
    plane.normal = p.vec3(Params::element("wall", w, "normal")).normalized();
    plane.material = wall_material;
    plane.name = p.text(Params::element("wall", w, "name"));
    if (plane.name.empty()) plane.name = fmt::format("wall[{}]", w);
    walls.planes.push_back(plane);
  }

  build_pipe_and_inlet(p, wall_material, particle_material);

  auto& state = world_.get<ParticleState>();
  auto& props = world_.get<ParticleProperties>();
  const double density = materials.materials[particle_material].density;
  double max_speed = 0;
  const auto& pipe = walls.pipe;
  for (std::size_t k = 0; k < p.count("particle"); ++k) {
    const Vec3 v = p.vec3(Params::element("particle", k, "velocity"));
    if (pipe) {
      const FitProblem why = particle_fit_problem(
          *pipe, p.vec3(Params::element("particle", k, "position")),
          p.real(Params::element("particle", k, "radius")), settings.overlap_warning);
      if (!why.message.empty())
        p.fail(Params::element("particle", k, why.radius ? "radius" : "position"), why.message);
    }
    append_particle(state, props, k, p.vec3(Params::element("particle", k, "position")), v,
                    p.vec3(Params::element("particle", k, "angular_velocity")),
                    p.real(Params::element("particle", k, "radius")), density, particle_material);
    max_speed = std::max(max_speed, v.norm());
  }
  if (p.has("particles.file")) {
    const std::filesystem::path scene_dir = std::filesystem::path(p.file()).parent_path();
    std::filesystem::path file = p.text("particles.file");
    if (file.is_relative()) file = scene_dir / file;
    const std::size_t explicit_count = state.size();
    for (const auto& q : read_particle_file(file.string())) {
      const FitProblem why =
          pipe ? particle_fit_problem(*pipe, q.position, q.radius, settings.overlap_warning)
               : FitProblem{};
      if (!why.message.empty())
        throw InputError(
            q.line > 0 ? fmt::format("{}:{}: {}: {}", file.string(), q.line,
                                     why.radius ? "radius" : "x, y, z", why.message)
                       : fmt::format("{}: particle {}: {}", file.string(), q.id, why.message));
      append_particle(state, props, explicit_count + q.id, q.position, q.velocity,
                      q.angular_velocity, q.radius, density, particle_material);
      max_speed = std::max(max_speed, q.velocity.norm());
    }
  }
  build_gas(p);
  auto& inlet = world_.get<Inlet>();
  inlet.next_id = state.size();
  for (std::uint64_t id : props.id)
    inlet.next_id = std::max(inlet.next_id, id + 1);
  set_impact_speed(p, max_speed);
  if (const ContactModel law = contact_model_named(p.text("dem.contact_model"));
      law != ContactModel::hertz_mindlin) {
    // Its stiffness is set at the expected impact speed (systems/linear_spring_dashpot.hpp).
    if (!(info_.impact_speed > 0))
      p.fail("dem.contact_model",
             "linear_spring_dashpot needs an impact speed for its stiffness and none can be "
             "inferred (no initial speed, inlet or gas): set check.impact_speed");
    materials.build_pairs(law, info_.impact_speed);
  }
  info_.wall_contacts = walls.count() > 0;
  info_.inlet = inlet.enabled;
  info_.pair_contacts = p.boolean("dem.pair_contacts") && (state.size() >= 2 || inlet.enabled);
  info_.dem = state.size() > 0 || inlet.enabled;
  if (!info_.dem && !info_.gas) // an empty particle file (scene rules cover the rest)
    p.fail("particles.file", "nothing to simulate: the file holds no particles");
  if (info_.gas && info_.dem) { // a whole multiple (scene rule gas_dt_multiple)
    info_.dem_steps_per_gas_step =
        std::uint64_t(std::llround(world_.get<GasSolverSettings>().dt / settings.dt));
    const GasSolverSettings& gas = world_.get<GasSolverSettings>();
    CouplingSettings& c = world_.get<CouplingSettings>();
    c.enabled = true;
    c.model = gas.model;
    c.drag_law =
        p.text("coupling.drag_law") == "di_felice" ? DragLaw::di_felice : DragLaw::schiller_naumann;
    c.gas = GasProperties{gas.density, gas.viscosity};
    c.eps_floor = p.real("coupling.eps_floor");
    c.refresh_steps = std::uint64_t(p.integer("coupling.refresh_steps")); // divides (rule)
    c.substeps = info_.dem_steps_per_gas_step;
    c.serial_below = std::size_t(p.integer("coupling.serial_below"));
    c.overlap = p.boolean("coupling.overlap");
    if (c.overlap) c.team = &team_;
  }
  settings.skin_ratio = p.real("dem.skin_ratio");
  settings.skin_steps = std::uint64_t(p.integer("dem.skin_steps"));
  settings.reorder_interval = std::uint64_t(p.integer("dem.reorder_interval"));
  settings.parallel.serial_below = std::size_t(p.integer("dem.serial_below"));
  settings.parallel.grain = std::size_t(p.integer("dem.parallel_grain"));
  if (world_.get<CouplingSettings>().team) settings.parallel.team = &team_;

  auto& monitor = world_.get<ImpactMonitor>();
  monitor.enabled = info_.monitor;
  if (info_.monitor && state.size() == 0) // an empty particle file
    p.fail("output.monitor", "needs at least one [[particle]] to follow");
  if (monitor.enabled) {
    monitor.last_velocity = state.velocity.get(0);
    monitor.initial_speed = monitor.last_velocity.norm();
    monitor.plane_enabled = p.has("output.monitor_plane_point"); // with its normal (rule)
    if (monitor.plane_enabled) {
      monitor.plane_point = p.vec3("output.monitor_plane_point");
      monitor.plane_normal = p.vec3("output.monitor_plane_normal").normalized();
    }
  }
  settings.runaway_speed = std::max(100.0, 10.0 * info_.impact_speed);
  bool elastic = true;
  for (const Material& m : materials.materials)
    elastic = elastic && m.restitution == 1.0;
  settings.closed_elastic = elastic && !walls.pipe && !info_.gas && !inlet.enabled;
  if (state.size() > 0 || inlet.enabled) {
    double r_min = props.radius.empty() ? inlet.particle_radius : props.radius[0];
    for (double r : props.radius)
      r_min = std::min(r_min, r);
    if (inlet.enabled) r_min = std::min(r_min, inlet.particle_radius);
    TimestepCheckInput check;
    check.dt = settings.dt;
    check.radius = r_min;
    check.particle = materials.materials[particle_material];
    check.wall = materials.materials[wall_material];
    check.walls = info_.wall_contacts;
    check.pairs = info_.pair_contacts;
    check.impact_speed = info_.impact_speed;
    check.impact_source = info_.impact_source;
    check.overlap_limit = settings.overlap_warning;
    check.model = materials.pairs.front().model;
    timestep_ = check_timestep(check);
    if (timestep_.verdict == "unstable" && !p.boolean("dem.allow_unstable"))
      p.fail("dem.dt", fmt::format("{:g} s is unstable ({}); use dem.dt <= {:.3g} s, or set "
                                   "dem.allow_unstable = true to run anyway",
                                   settings.dt, timestep_.reason, timestep_.recommended_dt));
  }
  fit_particle_rows(ParticleRows::from(world_)); // every per-particle component, one row each
}

// The largest expected impact speed: check.impact_speed if given, else the largest of the
// initial particle speeds, the inlet velocity and, with gas, the normal impact speed of the
// gas-carried particles (gas_impact_fraction x the bulk inlet velocity,
// engine/scene/timestep_check.hpp).
void Simulation::set_impact_speed(const Params& p, double initial_speed) {
  if (p.real("check.impact_speed") > 0) {
    info_.impact_speed = p.real("check.impact_speed");
    info_.impact_source = "check.impact_speed";
    return;
  }
  info_.impact_speed = initial_speed;
  info_.impact_source = "largest initial particle speed";
  const auto& inlet = world_.get<Inlet>();
  if (inlet.enabled && inlet.velocity > info_.impact_speed) {
    info_.impact_speed = inlet.velocity;
    info_.impact_source = "inlet.velocity";
  }
  const double gas = gas_impact_fraction * world_.get<GasSolverSettings>().inlet_velocity;
  if (info_.gas && gas > info_.impact_speed) {
    info_.impact_speed = gas;
    info_.impact_source = fmt::format("{:g} x gas.inlet_velocity: the normal impact speed of the "
                                      "gas-carried particles in the shipped bends",
                                      gas_impact_fraction);
  }
}

void Simulation::build_pipe_and_inlet(const Params& p, std::uint16_t wall_material,
                                      std::uint16_t particle_material) {
  auto& walls = world_.get<Walls>();
  const std::size_t segments = p.count("geometry.segment");
  if (!p.has("geometry.diameter")) return; // no pipe: no inlet, no probes (scene rules)
  std::vector<PipeSegmentSpec> pieces;
  for (std::size_t k = 0; k < segments; ++k) {
    auto key = [&](const char* f) { return Params::element("geometry.segment", k, f); };
    PipeSegmentSpec spec;
    const bool bend = p.text(key("kind")) == "bend";
    spec.kind = bend ? PipeSegmentSpec::Kind::bend : PipeSegmentSpec::Kind::straight;
    if (bend) { // the keys each kind needs are checked by the scene rule segment_keys
      spec.bend_radius = p.real(key("bend_radius"));
      spec.angle = p.real(key("angle")) * std::numbers::pi / 180.0;
      spec.turn = p.vec3(key("turn"));
    } else {
      spec.length = p.real(key("length"));
    }
    pieces.push_back(spec);
  }
  check_bend_turns(p, pieces);
  try {
    walls.pipe = build_pipe(p.real("geometry.diameter"), p.vec3("geometry.inlet_point"),
                            p.vec3("geometry.inlet_axis"), pieces, wall_material);
  } catch (const PipeSpecError& e) {
    p.fail(p.has(e.key) ? e.key : "geometry.diameter", e.detail);
  }
  const PipeSystem& pipe = *walls.pipe;

  auto& inlet = world_.get<Inlet>();
  inlet.mass_flux = p.real("inlet.mass_flux");
  inlet.enabled = inlet.mass_flux > 0;
  inlet.particle_radius = p.real("inlet.particle_radius");
  inlet.velocity = p.real("inlet.velocity");
  inlet.start_time = p.real("inlet.start");
  inlet.end_time = p.has("inlet.end") ? p.real("inlet.end") : 1e300;
  inlet.material = particle_material;
  inlet.density = world_.get<MaterialTable>().materials[particle_material].density;
  inlet.rng.seed(std::uint64_t(p.integer("scene.seed")));
  const double fraction = inlet_solids_fraction(inlet.mass_flux, inlet.density, inlet.velocity);
  if (inlet.enabled && fraction > random_close_packing)
    p.fail("inlet.mass_flux",
           fmt::format(
               "{:g} kg/(m^2 s) at inlet.velocity = {:g} m/s needs a solids volume fraction of "
               "{:.3g} at the inlet face (G_s / (rho_p v)), above random close packing {:g}; "
               "the random insertion reaches {:g}, i.e. at most {:.4g} kg/(m^2 s) here: lower "
               "inlet.mass_flux or raise inlet.velocity",
               inlet.mass_flux, inlet.velocity, fraction, random_close_packing,
               random_insertion_jamming,
               random_insertion_jamming * inlet.density * inlet.velocity));

  // Probes: stations measured from the exit of a bend (probe[].bend, the last by default).
  auto& probes = world_.get<ProbeSet>();
  probes.diameter = 2.0 * pipe.radius;
  std::vector<std::size_t> bends; // segment index of each bend, in pipe order
  for (std::size_t k = 0; k < pipe.segments.size(); ++k)
    if (pipe.segments[k].kind == PipeSegmentSpec::Kind::bend) bends.push_back(k);
  for (std::size_t k = 0; k < p.count("probe"); ++k) {
    auto key = [&](const char* f) { return Params::element("probe", k, f); };
    const std::int64_t asked = p.integer(key("bend"));
    if (asked > std::int64_t(bends.size()))
      p.fail(key("bend"), fmt::format("bend {} of a pipe with {} bend(s): count them along the "
                                      "pipe from 1 (0: the last)",
                                      asked, bends.size()));
    Probe probe;
    probe.bend = asked == 0 ? int(bends.size()) : int(asked);
    probe.bends = int(bends.size());
    const PipeSegment& bend = pipe.segments[bends[std::size_t(probe.bend - 1)]];
    probe.station = p.real(key("station"));
    const double s = bend.s_end + probe.station * probes.diameter;
    if (s > pipe.total_length)
      p.fail(key("station"),
             fmt::format("{:g} D lies past the outlet ({:g} diameters after {})", probe.station,
                         (pipe.total_length - bend.s_end) / probes.diameter,
                         probe.bends > 1 ? fmt::format("bend {}", probe.bend) : "the bend"));
    const CentrelineFrame frame = centreline_at(pipe, s);
    probe.point = frame.point;
    probe.axis = frame.tangent;
    // inner -> outer wall of that bend, across the pipe where the probe is (past a later
    // bend the direction is carried over, projected on the cross-section)
    Vec3 radial = bend.radial_out - bend.radial_out.dot(frame.tangent) * frame.tangent;
    if (radial.norm() < 0.1)
      p.fail(key("station"),
             fmt::format("{:g} D after bend {}: the pipe there runs along that bend's inner-outer "
                         "direction, so the probe has no inner and outer wall; measure it from a "
                         "later bend (probe[].bend)",
                         probe.station, probe.bend));
    probe.radial = radial.normalized();
    probe.binormal = probe.axis.cross(probe.radial);
    probe.name = p.text(key("name"));
    if (probe.name.empty()) // s/D after the bend (b2sD3: after bend 2, not the last)
      probe.name = probe.bend == probe.bends ? fmt::format("sD{:g}", probe.station)
                                             : fmt::format("b{}sD{:g}", probe.bend, probe.station);
    probe.t_start = p.real(key("t_start"));
    probe.t_end = p.has(key("t_end")) ? p.real(key("t_end")) : 1e300;
    probe.bins = int(p.integer(key("bins")));
    probe.map_bins = int(p.integer(key("map_bins")));
    probe.mass.assign(std::size_t(probe.bins), 0.0);
    probe.speed_mass.assign(std::size_t(probe.bins), 0.0);
    probe.axial_mass.assign(std::size_t(probe.bins), 0.0);
    probe.map_mass.assign(std::size_t(probe.map_bins) * std::size_t(probe.map_bins), 0.0);
    probes.probes.push_back(probe);
  }
}

void Simulation::build_gas(const Params& p) {
  const std::string model = p.text("gas.model");
  info_.gas = model != "none";
  info_.model = model == "none" ? "dem" : model;
  if (!info_.gas) return;
  const auto& walls = world_.get<Walls>(); // a gas phase has a pipe (scene rule gas_needs_pipe)
  GasSolverSettings& s = world_.get<GasSolverSettings>();
  s.model = model == "traditional" ? GasModel::traditional : GasModel::simplified;
  s.density = p.real("gas.density");
  s.viscosity = p.real("gas.viscosity");
  s.inlet_velocity = p.real("gas.inlet_velocity");
  s.dt = p.real("gas.dt");
  s.cell_size = p.real("gas.cell_size");
  s.turbulence = p.text("gas.turbulence") == "laminar" ? TurbulenceModel::laminar
                                                       : TurbulenceModel::mixing_length;
  s.inlet_profile =
      p.text("gas.inlet_profile") == "developed" ? InletProfile::developed : InletProfile::uniform;
  s.tolerance = p.real("gas.tolerance");
  s.max_iterations = int(p.integer("gas.max_iterations"));
  s.gravity = p.vec3("scene.gravity");
  gas_cfl_ = check_gas_cfl(s.inlet_velocity, s.dt, s.cell_size, s.max_substep_cfl);
  try {
    init_gas_world(world_, *walls.pipe, s, FluidGridOptions{});
  } catch (const std::invalid_argument& e) {
    p.fail("gas.model", e.what());
  }
  set_gas_pressure_stations(world_, *walls.pipe);
}

void Simulation::build_stages() {
  const bool coupled = world_.get<CouplingSettings>().enabled;
  if (info_.gas) {
    add_gas_systems(gas_, world_.get<GasSolverSettings>());
    gas_.build(world_, profiler_);
  }
  if (coupled) {
    close_.add(system_node<&coupling_close_interval>("coupling_close_interval"));
    freeze_.add(system_node<&coupling_freeze_gas_field>("coupling_freeze_gas_field"));
    close_.build(world_, profiler_);
    freeze_.build(world_, profiler_);
    World& w = world_;
    coupling_initial_state(w.get<FluidGrid>(), w.get<CouplingSettings>(), w.get<ParticleState>(),
                           w.get<ParticleProperties>(), w.get<CellStencils>(),
                           w.get<CouplingAccumulator>(), w.get<GasDragCoefficient>(),
                           w.get<GasVolumeFraction>(), w.get<CouplingReport>());
    freeze_.run_sequential(); // the field of t = 0
  }
  if (!info_.dem) return; // gas-only scene: no DEM systems at all
  // Contact forces at t = 0, so the first half kick sees them.
  if (info_.wall_contacts) setup_.add(system_node<&wall_contact>("wall_contact"));
  if (info_.pair_contacts) {
    setup_.add(system_node<&broadphase>("broadphase"));
    setup_.add(system_node<&pair_contact>("pair_contact"));
  }
  step_.add(system_node<&integrate_kick_drift>("integrate_kick_drift"));
  // Probes see the drift velocity (before the second kick), so crossings are exact.
  if (!world_.get<ProbeSet>().probes.empty()) step_.add(system_node<&probe_sample>("probe_sample"));
  if (info_.wall_contacts) step_.add(system_node<&wall_contact>("wall_contact"));
  if (info_.pair_contacts) {
    step_.add(system_node<&broadphase>("broadphase"));
    step_.add(system_node<&pair_contact>("pair_contact"));
  }
  if (coupled) { // on the frozen gas field of the interval's start (docs/coupling.md)
    step_.add(system_node<&coupling_refresh>("coupling_refresh"));
    step_.add(system_node<&fluid_force>("fluid_force"));
  }
  step_.add(system_node<&integrate_kick>("integrate_kick"));
  step_.add(system_node<&stability_guard>("stability_guard"));
  if (info_.monitor) step_.add(system_node<&impact_monitor>("impact_monitor"));
  // Population changes last: forces of this step stay aligned with their particles.
  if (coupled) step_.add(system_node<&coupling_pay_leaving>("coupling_pay_leaving"));
  if (world_.get<Walls>().pipe) step_.add(system_node<&outlet_removal>("outlet_removal"));
  if (info_.inlet) step_.add(system_node<&inlet_insertion>("inlet_insertion"));
  if (info_.pair_contacts && world_.get<DemSettings>().reorder_interval > 0)
    step_.add(system_node<&reorder_particles>("reorder_particles"));
  setup_.build(world_, profiler_);
  step_.build(world_, profiler_);
}

nlohmann::json Simulation::metrics() const {
  nlohmann::json m = nlohmann::json::object();
  const auto& monitor = world_.get<ImpactMonitor>();
  const auto& props = world_.get<ParticleProperties>();
  if (monitor.enabled && props.size() > 0) {
    const double diameter = 2.0 * props.radius[0];
    m["collisions"] = monitor.collisions.size();
    m["max_overlap_m"] = monitor.max_overlap;
    m["max_overlap_percent_of_diameter"] = 100.0 * monitor.max_overlap / diameter;
    if (!monitor.collisions.empty()) {
      const Collision& c = monitor.collisions.front();
      const bool ended = c.t_end > c.t_begin;
      m["first_collision"] = {
          {"t_begin", c.t_begin},
          {"t_end", ended ? nlohmann::json(c.t_end) : nlohmann::json()},
          {"duration", ended ? nlohmann::json(c.t_end - c.t_begin) : nlohmann::json()},
          {"speed_in", c.speed_in},
          {"speed_out", ended ? nlohmann::json(c.speed_out) : nlohmann::json()},
          {"restitution",
           ended && c.speed_in > 0 ? nlohmann::json(c.speed_out / c.speed_in) : nlohmann::json()},
          {"max_overlap_m", c.max_overlap}};
    }
    if (monitor.plane_enabled) {
      const double initial = monitor.initial_speed;
      double err = 0;
      for (double v : monitor.crossing_speeds)
        err = std::max(err, std::abs(v - initial));
      m["plane_crossings"] = monitor.crossing_speeds.size();
      m["energy_error_percent"] = initial > 0 ? 100.0 * err / initial : 0.0;
    }
  }
  return m;
}

bool Simulation::advance(std::uint64_t steps, bool sequential) {
  const auto& settings = world_.get<DemSettings>();
  auto& clock = world_.get<SimClock>();
  auto run_stage = [&](Stage& s) { sequential ? s.run_sequential() : s.run(); };
  if (!set_up_) {
    run_stage(setup_);
    set_up_ = true;
  }
  for (std::uint64_t k = 0; k < steps; ++k) {
    clock.step += 1;
    clock.time = double(clock.step) * settings.dt;
    run_stage(step_);
    if (world_.get<Diagnostics>().fatal) return false;
  }
  return true;
}

bool Simulation::advance_tick(bool sequential) {
  if (!info_.gas) return advance(1, sequential);
  auto& clock = world_.get<SimClock>();
  const double gas_dt = world_.get<GasSolverSettings>().dt;
  auto gas_step = [&] { sequential ? gas_.run_sequential() : gas_.run(); };
  auto gas_failed = [&] {
    if (world_.get<GasMonitor>().non_finite == 0) return false;
    world_.get<Diagnostics>().fatal = true;
    return true;
  };
  if (!info_.dem) {
    clock.gas_step += 1;
    clock.time = double(clock.gas_step) * gas_dt;
    gas_step();
    return !gas_failed();
  }
  auto run = [&](Stage& s) { sequential ? s.run_sequential() : s.run(); };
  // Time contract (docs/coupling.md): the DEM sub-steps of [t_k, t_k+1] run on the frozen gas
  // field of t_k. Without overlap the gas step to t_k+1 then takes their mean reaction;
  // with overlap it runs beside them (the DEM only reads the frozen copy and writes the
  // particle components; the gas stage reads the clock's gas_step only) and takes the
  // reaction of [t_k-1, t_k].
  bool dem_ok = true;
  if (world_.get<CouplingSettings>().overlap) {
    clock.gas_step += 1;
    // The DEM runs isolated: while it waits inside a loop of its own it cannot take up the
    // gas branch, so the thread that serves the team below never serves itself.
    std::atomic<bool> dem_started{false}, dem_done{false};
    tbb::parallel_invoke(
        [&] {
          tbb::this_task_arena::isolate([&] {
            dem_started.store(true, std::memory_order_release);
            struct Done {
              std::atomic<bool>& done;
              ~Done() { done.store(true, std::memory_order_release); }
            } done{dem_done};
            dem_ok = advance(info_.dem_steps_per_gas_step, sequential);
          });
        },
        [&] {
          gas_step();
          if (dem_started.load(std::memory_order_acquire)) team_.serve(dem_done);
        });
    if (!dem_ok || gas_failed()) return false;
    run(close_);
  } else {
    if (!advance(info_.dem_steps_per_gas_step, sequential)) return false;
    run(close_);
    clock.gas_step += 1;
    gas_step();
    if (gas_failed()) return false;
  }
  clock.time = double(clock.gas_step) * gas_dt;
  run(freeze_);
  return true;
}

ProgressStatus Simulation::progress_status() const {
  ProgressStatus st;
  if (info_.dem) st.particles = world_.get<ParticleState>().size();
  if (info_.gas && !world_.get<GasMonitor>().pressure_drop.empty())
    st.pressure_drop = world_.get<GasMonitor>().pressure_drop.back();
  return st;
}

double Simulation::tick_seconds() const {
  return info_.gas ? world_.get<GasSolverSettings>().dt : world_.get<DemSettings>().dt;
}

RunResult Simulation::run(const RunOptions& options) {
  RunResult result;
  auto& clock = world_.get<SimClock>();
  auto& diagnostics = world_.get<Diagnostics>();
  const double tick = tick_seconds();
  const std::uint64_t steps = std::uint64_t(std::llround(info_.duration / tick));
  auto every = [&](double interval) -> std::uint64_t {
    return interval > 0 ? std::max<std::uint64_t>(1, std::uint64_t(std::llround(interval / tick)))
                        : 0;
  };
  const std::uint64_t snapshot_every = every(info_.snapshot_interval);
  const std::uint64_t checkpoint_every = every(options.checkpoint_every);
  const std::string checkpoint_path = !options.checkpoint_path.empty() ? options.checkpoint_path
                                      : options.out_dir.empty()
                                          ? std::string()
                                          : options.out_dir + "/checkpoint.h5";
  const std::uint64_t first = ticks_done(); // > 0 on restart
  FluidOutputSeries gas_series;
  gas_series.dir = options.out_dir;
  // A gas output that cannot be written or read back is an output error (exit 2, the
  // summary marked failed), not the solver's.
  auto gas_output = [](auto&& io) {
    try {
      io();
    } catch (const GasOutputError& e) {
      throw InputError(e.what());
    }
  };
  auto write_gas = [&] {
    if (!info_.gas || options.out_dir.empty()) return;
    gas_output([&] {
      write_fluid_output(world_.get<FluidGrid>(), gas_output_fields(world_), clock.time,
                         gas_series);
    });
  };
  auto checkpoint = [&] {
    if (checkpoint_every == 0 || checkpoint_path.empty()) return;
    write_checkpoint(*this, checkpoint_path);
    result.checkpoint = checkpoint_path;
  };
  std::unique_ptr<SnapshotWriter> snapshots;
  auto seen_gas = [&]() -> const Vec3Array* {
    return world_.get<CouplingSettings>().enabled ? &world_.get<ParticleGasState>().gas_velocity
                                                  : nullptr;
  };
  Progress progress(options.progress, info_.duration);
  const auto t0 = ProfileClock::now();
  try {
    if (!options.out_dir.empty()) {
      std::error_code ec; // the CLI checked the folder (engine/io/output_dir.hpp); others too
      std::filesystem::create_directories(options.out_dir, ec);
      if (ec)
        throw InputError(
            fmt::format("{}: cannot create the output folder: {}", options.out_dir, ec.message()));
      std::filesystem::remove(options.out_dir + "/summary.json", ec);
      if (info_.dem) {
        snapshots =
            std::make_unique<SnapshotWriter>(options.out_dir, "particles", resolved_config_);
        if (first > 0 && !options.continued_snapshots.empty())
          snapshots->carry_over(options.continued_snapshots, clock.time);
        // The first snapshot, or (on restart) the one due at the restart time.
        if (snapshots->count() == 0 || (snapshot_every && first % snapshot_every == 0))
          snapshots->write(world_.get<ParticleState>(), world_.get<ParticleProperties>(),
                           clock.time, seen_gas());
      }
      if (first == 0)
        write_gas();
      else if (info_.gas) { // a restart: continue the gas series already in the folder
        gas_output([&] { resume_fluid_output(gas_series, clock.time); });
        // as the particles: the one due at the restart time (the earlier run's last one,
        // written at its end off the interval, is not part of the continued series)
        if (snapshot_every && first % snapshot_every == 0) write_gas();
      }
      if (const auto& pipe = world_.get<Walls>().pipe)
        write_pipe_surface(pipe_surface(*pipe), options.out_dir);
    }
    for (std::uint64_t k = first + 1; k <= steps; ++k) {
      const bool ok = advance_tick(options.sequential);
      result.steps = k;
      if (!ok) {
        if (world_.get<GasMonitor>().non_finite > 0) {
          result.failure = fmt::format(
              "non-finite gas velocity at t = {:.6g} s (max CFL {:.3g}); reduce gas.dt or refine "
              "nothing else until the CFL is below the sub-stepping limit",
              clock.time, world_.get<GasMonitor>().max_cfl);
        } else {
          result.unstable = true;
          result.failure = fmt::format(
              "{}: the time step is too large for the contact stiffness; run `elbow check` and "
              "reduce dem.dt{}",
              diagnostics.fatal_reason,
              snapshots ? " (particles.h5 keeps the snapshots before the blow-up)" : "");
        }
        break;
      }
      if ((snapshot_every && k % snapshot_every == 0) || k == steps) {
        if (snapshots)
          snapshots->write(world_.get<ParticleState>(), world_.get<ParticleProperties>(),
                           clock.time, seen_gas());
        write_gas();
      }
      if ((checkpoint_every && k % checkpoint_every == 0) || k == steps) checkpoint();
      progress.update(clock.time, k, [&] { return progress_status(); });
      // Between ticks the state is consistent: stop here when asked to.
      if (interrupt_requested() && k < steps) {
        result.interrupted = true;
        if (checkpoint_every && k % checkpoint_every != 0) checkpoint();
        break;
      }
    }
    if (steps <= first) result.steps = first;
    progress.finish();
    result.wall_seconds = std::chrono::duration<double>(ProfileClock::now() - t0).count();
    result.simulated_time = clock.time;
    result.completed = result.failure.empty() && !result.interrupted;
    result.summary = make_summary(*this, result, options);
    const ProbeSet& probes = world_.get<ProbeSet>();
    // A scene without particles (a gas-only run of a conveying scene, inlet.mass_flux = 0)
    // has nothing for its probes: one note instead of a line and a warning per probe.
    const bool probes_unused = !info_.dem && !probes.probes.empty();
    if (probes_unused)
      result.summary["stability"]["notes"].push_back(fmt::format(
          "the scene has no particles (inlet.mass_flux = 0 and no [[particle]]): its {} "
          "probe(s) are not sampled or written",
          probes.probes.size()));
    else
      for (const auto& w : probe_window_warnings(probes, result.simulated_time))
        result.summary["stability"]["warnings"].push_back(w);
    if (!options.out_dir.empty()) {
      std::vector<std::string> files;
      auto wrote = [&](const std::string& name) { files.push_back(options.out_dir + "/" + name); };
      wrote("summary.json");
      // An interrupted run keeps its snapshots so far as a complete file, and a run the guard
      // stopped keeps the ones written before the blow-up.
      const bool keep_snapshots =
          snapshots && (result.completed || result.interrupted || result.unstable);
      if (keep_snapshots) wrote("particles.h5"), wrote("particles.xdmf");
      if (info_.gas) {
        wrote("gas.xdmf"), wrote("gas_grid.h5");
        for (const auto& f : gas_series.files)
          wrote(f);
      }
      if (world_.get<Walls>().pipe) wrote("pipe.xdmf"), wrote("pipe.h5");
      if (!result.checkpoint.empty()) files.push_back(result.checkpoint);
      result.summary["probes"] =
          probes_unused ? nlohmann::json::array()
                        : write_probe_outputs(probes, options.out_dir, info_.name, options.plots,
                                              result.simulated_time, files);
      result.summary["files"] = files;
      if (keep_snapshots) snapshots->finish();
      snapshots.reset(); // an unfinished file is removed
      write_json_atomically(options.out_dir + "/summary.json", result.summary);
    }
  } catch (const InputError& e) { // an output could not be written (disk full, permissions)
    snapshots.reset();
    if (!options.out_dir.empty()) {
      result.failure = e.what();
      result.completed = result.interrupted = false;
      result.simulated_time = clock.time;
      try {
        write_json_atomically(options.out_dir + "/summary.json",
                              make_summary(*this, result, options));
      } catch (const InputError&) { // nowhere to say it but stderr
      }
    }
    throw;
  }
  return result;
}

} // namespace elbow
