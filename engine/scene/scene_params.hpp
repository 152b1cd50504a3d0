// SPDX-License-Identifier: MIT
// Typed scene parameters: every key of the key table (engine/scene/scene_keys.cpp) bound
// once to a member of a struct, and parsed once, after validation, by typed_parameters().
// The scene builder reads these structs; Params keeps where each value came from, for
// errors at the key's line (Params::fail). A test checks that the bindings and the key table
// name the same keys with the same types (tests/test_scene_params.cpp).
#pragma once
#include "components/vec3.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/scene_keys.hpp"
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace elbow {

// A key bound to a member: `name` is the key's last part, the section gives the rest.
template <class S, class M>
struct KeyBinding {
  std::string_view name;
  M S::*member;
};
template <class S, class M>
constexpr KeyBinding<S, M> key(std::string_view name, M S::*member) {
  return {name, member};
}

struct SceneSection {
  std::string name;
  double duration = 0;
  Vec3 gravity = Vec3::Zero();
  std::int64_t seed = 0;
  static constexpr auto keys() {
    return std::tuple{key("name", &SceneSection::name), key("duration", &SceneSection::duration),
                      key("gravity", &SceneSection::gravity), key("seed", &SceneSection::seed)};
  }
};

struct DemSection {
  double dt = 0;
  std::string contact_model;
  bool pair_contacts = false, allow_unstable = false;
  std::int64_t serial_below = 0, parallel_grain = 0;
  double skin_ratio = 0;
  std::int64_t skin_steps = 0, reorder_interval = 0;
  double overlap_warning = 0;
  static constexpr auto keys() {
    return std::tuple{key("dt", &DemSection::dt),
                      key("contact_model", &DemSection::contact_model),
                      key("pair_contacts", &DemSection::pair_contacts),
                      key("allow_unstable", &DemSection::allow_unstable),
                      key("serial_below", &DemSection::serial_below),
                      key("parallel_grain", &DemSection::parallel_grain),
                      key("skin_ratio", &DemSection::skin_ratio),
                      key("skin_steps", &DemSection::skin_steps),
                      key("reorder_interval", &DemSection::reorder_interval),
                      key("overlap_warning", &DemSection::overlap_warning)};
  }
};

struct MaterialSection {
  double density = 0, shear_modulus = 0, poisson = 0, restitution = 0, friction = 0,
         rolling_friction = 0;
  static constexpr auto keys() {
    return std::tuple{key("density", &MaterialSection::density),
                      key("shear_modulus", &MaterialSection::shear_modulus),
                      key("poisson", &MaterialSection::poisson),
                      key("restitution", &MaterialSection::restitution),
                      key("friction", &MaterialSection::friction),
                      key("rolling_friction", &MaterialSection::rolling_friction)};
  }
};

struct ParticlesSection {
  std::optional<std::string> file;
  static constexpr auto keys() { return std::tuple{key("file", &ParticlesSection::file)}; }
};

struct ParticleEntry {
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), angular_velocity = Vec3::Zero();
  double radius = 0;
  static constexpr auto keys() {
    return std::tuple{key("position", &ParticleEntry::position),
                      key("velocity", &ParticleEntry::velocity),
                      key("angular_velocity", &ParticleEntry::angular_velocity),
                      key("radius", &ParticleEntry::radius)};
  }
};

struct SegmentEntry {
  std::string kind;
  std::optional<double> length, bend_radius, angle; // the ones its kind needs (scene rule)
  std::optional<Vec3> turn;
  static constexpr auto keys() {
    return std::tuple{key("kind", &SegmentEntry::kind), key("length", &SegmentEntry::length),
                      key("bend_radius", &SegmentEntry::bend_radius),
                      key("angle", &SegmentEntry::angle), key("turn", &SegmentEntry::turn)};
  }
};

struct GeometrySection {
  std::optional<double> diameter; // none: no pipe
  Vec3 inlet_point = Vec3::Zero(), inlet_axis = Vec3::Zero();
  std::vector<SegmentEntry> segment;
  static constexpr auto keys() {
    return std::tuple{key("diameter", &GeometrySection::diameter),
                      key("inlet_point", &GeometrySection::inlet_point),
                      key("inlet_axis", &GeometrySection::inlet_axis),
                      key("segment", &GeometrySection::segment)};
  }
};

struct SizeClassEntry {
  double diameter = 0, mass_fraction = 0;
  static constexpr auto keys() {
    return std::tuple{key("diameter", &SizeClassEntry::diameter),
                      key("mass_fraction", &SizeClassEntry::mass_fraction)};
  }
};

struct InletSection {
  double mass_flux = 0, particle_radius = 0, velocity = 0, start = 0;
  std::optional<double> end;
  std::string size_distribution;
  std::vector<SizeClassEntry> size_class;
  std::optional<double> rosin_rammler_diameter, rosin_rammler_spread, min_diameter, max_diameter;
  std::int64_t size_classes = 0;
  static constexpr auto keys() {
    return std::tuple{key("mass_flux", &InletSection::mass_flux),
                      key("particle_radius", &InletSection::particle_radius),
                      key("size_distribution", &InletSection::size_distribution),
                      key("size_class", &InletSection::size_class),
                      key("rosin_rammler_diameter", &InletSection::rosin_rammler_diameter),
                      key("rosin_rammler_spread", &InletSection::rosin_rammler_spread),
                      key("min_diameter", &InletSection::min_diameter),
                      key("max_diameter", &InletSection::max_diameter),
                      key("size_classes", &InletSection::size_classes),
                      key("velocity", &InletSection::velocity),
                      key("start", &InletSection::start),
                      key("end", &InletSection::end)};
  }
};

struct ProbeEntry {
  std::string name;
  double station = 0;
  std::int64_t bend = 0;
  double t_start = 0;
  std::optional<double> t_end;
  std::int64_t bins = 0, map_bins = 0;
  static constexpr auto keys() {
    return std::tuple{key("name", &ProbeEntry::name),        key("station", &ProbeEntry::station),
                      key("bend", &ProbeEntry::bend),        key("t_start", &ProbeEntry::t_start),
                      key("t_end", &ProbeEntry::t_end),      key("bins", &ProbeEntry::bins),
                      key("map_bins", &ProbeEntry::map_bins)};
  }
};

struct GasSection {
  std::string model;
  double density = 0, viscosity = 0, inlet_velocity = 0, dt = 0, cell_size = 0;
  std::string turbulence, inlet_profile;
  double inlet_turbulence_intensity = 0, inlet_length_scale = 0;
  double tolerance = 0;
  std::int64_t max_iterations = 0;
  static constexpr auto keys() {
    return std::tuple{key("model", &GasSection::model),
                      key("density", &GasSection::density),
                      key("viscosity", &GasSection::viscosity),
                      key("inlet_velocity", &GasSection::inlet_velocity),
                      key("dt", &GasSection::dt),
                      key("cell_size", &GasSection::cell_size),
                      key("turbulence", &GasSection::turbulence),
                      key("inlet_profile", &GasSection::inlet_profile),
                      key("inlet_turbulence_intensity", &GasSection::inlet_turbulence_intensity),
                      key("inlet_length_scale", &GasSection::inlet_length_scale),
                      key("tolerance", &GasSection::tolerance),
                      key("max_iterations", &GasSection::max_iterations)};
  }
};

struct CouplingSection {
  std::string drag_law;
  double eps_floor = 0;
  std::int64_t refresh_steps = 0;
  bool overlap = false;
  std::int64_t serial_below = 0;
  static constexpr auto keys() {
    return std::tuple{key("drag_law", &CouplingSection::drag_law),
                      key("eps_floor", &CouplingSection::eps_floor),
                      key("refresh_steps", &CouplingSection::refresh_steps),
                      key("overlap", &CouplingSection::overlap),
                      key("serial_below", &CouplingSection::serial_below)};
  }
};

struct WallEntry {
  Vec3 point = Vec3::Zero(), normal = Vec3::Zero();
  std::string name;
  static constexpr auto keys() {
    return std::tuple{key("point", &WallEntry::point), key("normal", &WallEntry::normal),
                      key("name", &WallEntry::name)};
  }
};

struct WearSection {
  double start = 0, flow_stress = 0, vickers_hardness = 0, oka_wear_constant = 0;
  static constexpr auto keys() {
    return std::tuple{key("start", &WearSection::start),
                      key("flow_stress", &WearSection::flow_stress),
                      key("vickers_hardness", &WearSection::vickers_hardness),
                      key("oka_wear_constant", &WearSection::oka_wear_constant)};
  }
};

struct OutputSection {
  double snapshot_interval = 0;
  bool monitor = false;
  std::optional<Vec3> monitor_plane_point, monitor_plane_normal; // both or neither (rule)
  static constexpr auto keys() {
    return std::tuple{key("snapshot_interval", &OutputSection::snapshot_interval),
                      key("monitor", &OutputSection::monitor),
                      key("monitor_plane_point", &OutputSection::monitor_plane_point),
                      key("monitor_plane_normal", &OutputSection::monitor_plane_normal)};
  }
};

struct CheckSection {
  double impact_speed = 0;
  static constexpr auto keys() {
    return std::tuple{key("impact_speed", &CheckSection::impact_speed)};
  }
};

struct SceneParams {
  SceneSection scene;
  DemSection dem;
  MaterialSection particle_material, wall_material;
  ParticlesSection particles;
  std::vector<ParticleEntry> particle;
  GeometrySection geometry;
  InletSection inlet;
  std::vector<ProbeEntry> probe;
  GasSection gas;
  CouplingSection coupling;
  std::vector<WallEntry> wall;
  WearSection wear;
  OutputSection output;
  CheckSection check;
  static constexpr auto keys() {
    return std::tuple{key("scene", &SceneParams::scene),
                      key("dem", &SceneParams::dem),
                      key("material.particle", &SceneParams::particle_material),
                      key("material.wall", &SceneParams::wall_material),
                      key("particles", &SceneParams::particles),
                      key("particle", &SceneParams::particle),
                      key("geometry", &SceneParams::geometry),
                      key("inlet", &SceneParams::inlet),
                      key("probe", &SceneParams::probe),
                      key("gas", &SceneParams::gas),
                      key("coupling", &SceneParams::coupling),
                      key("wall", &SceneParams::wall),
                      key("wear", &SceneParams::wear),
                      key("output", &SceneParams::output),
                      key("check", &SceneParams::check)};
  }
};

// Every bound value, read once from validated parameters (engine/scene/scene_params.cpp).
SceneParams typed_parameters(const Params& params);

// The bound keys as the key table names them ("dem.dt", "probe[].station") with the type
// each member takes, for the test that holds bindings and key table together.
struct BoundKey {
  std::string name;
  KeyType type;
  bool optional = false; // a std::optional member: the key may be absent
};
std::vector<BoundKey> bound_keys();

} // namespace elbow
