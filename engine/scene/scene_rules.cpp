// SPDX-License-Identifier: MIT
// The rules between scene keys (engine/scene/scene_keys.hpp, SceneRule), each reported at
// the key to change, and checked in declared order after the per-key checks.
#include "engine/scene/inlet_sizes.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/scene_keys.hpp"
#include "engine/scene/scene_params.hpp"
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <utility>

namespace elbow {
namespace {

// ---- Rules between keys, on the typed parameters (engine/scene/scene_params.hpp). Each is
// reported at the key to change (Params::fail).
bool has_dem(const SceneParams& s) { // particles move: explicit ones, a file, or an inlet
  return !s.particle.empty() || s.particles.file || (s.inlet.mass_flux > 0 && s.geometry.diameter);
}
bool has_gas(const SceneParams& s) {
  return s.gas.model != "none";
}
double quarter_diameter(const SceneParams& s) {
  return 0.25 * *s.geometry.diameter;
}

void rule_dem_dt(const Params& p, const SceneParams& s) {
  if (s.dem.dt > s.scene.duration)
    p.fail("dem.dt",
           fmt::format("{:g} s exceeds scene.duration = {:g} s", s.dem.dt, s.scene.duration));
}
void rule_gas_dt(const Params& p, const SceneParams& s) {
  if (has_gas(s) && s.gas.dt > s.scene.duration)
    p.fail("gas.dt",
           fmt::format("{:g} s exceeds scene.duration = {:g} s", s.gas.dt, s.scene.duration));
}
void rule_gas_dt_multiple(const Params& p, const SceneParams& s) {
  if (!has_gas(s) || !has_dem(s)) return;
  const double ratio = s.gas.dt / s.dem.dt;
  const double n = std::round(ratio);
  if (n < 1 || std::abs(ratio - n) > 1e-6 * ratio)
    p.fail("gas.dt",
           fmt::format("{:g} s must be a whole multiple of dem.dt = {:g} s", s.gas.dt, s.dem.dt));
}
void rule_refresh_divides(const Params& p, const SceneParams& s) {
  if (!has_gas(s) || !has_dem(s)) return;
  const auto substeps = std::llround(s.gas.dt / s.dem.dt);
  const auto k = s.coupling.refresh_steps;
  if (substeps % k != 0)
    p.fail("coupling.refresh_steps",
           fmt::format("{} must divide the {} DEM sub-steps per gas step (gas.dt / dem.dt)", k,
                       substeps));
}
void rule_nothing(const Params& p, const SceneParams& s) {
  if (!has_dem(s) && !has_gas(s))
    p.fail("scene.duration",
           "nothing to simulate: no particles, no inlet and gas.model = \"none\"");
}
void rule_segments_need_diameter(const Params& p, const SceneParams& s) {
  if (!s.geometry.segment.empty() && !s.geometry.diameter)
    p.fail("geometry.diameter", "[[geometry.segment]] needs geometry.diameter");
}
void rule_pipe_needs_segment(const Params& p, const SceneParams& s) {
  if (s.geometry.diameter && s.geometry.segment.empty())
    p.fail("geometry.diameter", "the pipe needs at least one [[geometry.segment]]");
}
void rule_segment_keys(const Params& p, const SceneParams& s) {
  for (std::size_t k = 0; k < s.geometry.segment.size(); ++k) {
    const SegmentEntry& e = s.geometry.segment[k];
    auto key = [&](const char* f) { return Params::element("geometry.segment", k, f); };
    const bool bend = e.kind == "bend";
    const char* what = bend ? "bend" : "straight leg";
    const std::pair<const char*, bool> given[] = {{"length", e.length.has_value()},
                                                  {"bend_radius", e.bend_radius.has_value()},
                                                  {"angle", e.angle.has_value()},
                                                  {"turn", e.turn.has_value()}};
    for (const auto& [f, has] : given) {
      const bool used = bend ? std::string_view(f) != "length" : std::string_view(f) == "length";
      if (used && !has) p.fail(key("kind"), fmt::format("a {} needs {}", what, key(f)));
      if (!used && has) p.fail(key(f), fmt::format("not used by a {}", what));
    }
  }
}
void rule_inlet_needs_pipe(const Params& p, const SceneParams& s) {
  if (s.inlet.mass_flux > 0 && !s.geometry.diameter)
    p.fail("inlet.mass_flux", "an inlet needs a pipe (geometry.*)");
}
// The inlet's sizes: each distribution's own keys, and only those.
void rule_inlet_sizes(const Params& p, const SceneParams& s) {
  const InletSection& in = s.inlet;
  const std::string& kind = in.size_distribution;
  const auto needs = [&](bool has, const char* key) {
    if (!has) p.fail("inlet.size_distribution", fmt::format("\"{}\" needs {}", kind, key));
  };
  const auto unused = [&](bool has, const std::string& key) {
    if (has) p.fail(key, fmt::format("not used with inlet.size_distribution = \"{}\"", kind));
  };
  if (kind != "single") unused(p.given("inlet.particle_radius"), "inlet.particle_radius");
  if (kind == "list") {
    needs(!in.size_class.empty(), "[[inlet.size_class]] tables (diameter, mass_fraction)");
    double sum = 0;
    for (const SizeClassEntry& e : in.size_class)
      sum += e.mass_fraction;
    if (std::abs(sum - 1.0) > 1e-3)
      p.fail(Params::element("inlet.size_class", 0, "mass_fraction"),
             fmt::format("the {} classes' mass fractions sum to {:.6g}, not 1",
                         in.size_class.size(), sum));
  } else if (!in.size_class.empty()) {
    unused(true, Params::element("inlet.size_class", 0, "diameter"));
  }
  const bool rr = kind == "rosin_rammler";
  if (rr) {
    needs(in.rosin_rammler_diameter.has_value(), "inlet.rosin_rammler_diameter");
    needs(in.rosin_rammler_spread.has_value(), "inlet.rosin_rammler_spread");
    const SizeDistribution sizes = inlet_size_distribution(in);
    if (!(smallest_diameter(sizes) < largest_diameter(sizes)))
      p.fail(in.min_diameter ? "inlet.min_diameter" : "inlet.max_diameter",
             fmt::format("the sizes run from {:g} to {:g} m: inlet.min_diameter must be below "
                         "inlet.max_diameter",
                         smallest_diameter(sizes), largest_diameter(sizes)));
  } else {
    unused(in.rosin_rammler_diameter.has_value(), "inlet.rosin_rammler_diameter");
    unused(in.rosin_rammler_spread.has_value(), "inlet.rosin_rammler_spread");
    unused(in.min_diameter.has_value(), "inlet.min_diameter");
    unused(in.max_diameter.has_value(), "inlet.max_diameter");
    unused(p.given("inlet.size_classes"), "inlet.size_classes");
  }
}
void rule_inlet_particle_fits(const Params& p, const SceneParams& s) {
  if (!(s.inlet.mass_flux > 0 && s.geometry.diameter)) return;
  const double largest = largest_diameter(inlet_size_distribution(s.inlet));
  if (0.5 * largest >= quarter_diameter(s)) {
    const std::string kind = s.inlet.size_distribution;
    std::size_t widest = 0; // the listed class to change
    for (std::size_t k = 0; k < s.inlet.size_class.size(); ++k)
      if (s.inlet.size_class[k].diameter > s.inlet.size_class[widest].diameter) widest = k;
    p.fail(kind == "single" ? "inlet.particle_radius"
           : kind == "rosin_rammler"
               ? (s.inlet.max_diameter ? "inlet.max_diameter" : "inlet.rosin_rammler_diameter")
               : Params::element("inlet.size_class", widest, "diameter"),
           kind == "single" ? std::string("must be less than a quarter of the pipe diameter")
                            : fmt::format("the largest particle, {:g} m across, must be less than "
                                          "half the pipe diameter",
                                          largest));
  }
}
void rule_probes_need_bend(const Params& p, const SceneParams& s) {
  if (s.probe.empty()) return;
  if (!s.geometry.diameter) p.fail("probe[0].station", "probes need a pipe (geometry.*)");
  for (const SegmentEntry& e : s.geometry.segment)
    if (e.kind == "bend") return;
  p.fail("probe[0].station", "probes are placed downstream of a bend; the pipe has none");
}
void rule_monitor_needs_particle(const Params& p, const SceneParams& s) {
  if (s.output.monitor && s.particle.empty() && !s.particles.file)
    p.fail("output.monitor", "needs at least one [[particle]] to follow");
}
void rule_monitor_plane(const Params& p, const SceneParams& s) {
  const bool point = s.output.monitor_plane_point.has_value();
  if (point != s.output.monitor_plane_normal.has_value())
    p.fail(point ? "output.monitor_plane_point" : "output.monitor_plane_normal",
           "output.monitor_plane_point and output.monitor_plane_normal go together");
}
void rule_gas_needs_pipe(const Params& p, const SceneParams& s) {
  if (has_gas(s) && !s.geometry.diameter)
    p.fail("gas.model", "a gas phase needs a pipe (geometry.*)");
}
void rule_gas_cell_fits(const Params& p, const SceneParams& s) {
  if (has_gas(s) && s.geometry.diameter && s.gas.cell_size > quarter_diameter(s))
    p.fail("gas.cell_size", fmt::format("{:g} m is too coarse: use at most D/4 = {:g} m",
                                        s.gas.cell_size, quarter_diameter(s)));
}
// The gas solver is incompressible: valid to Mach 0.3, here in air at 20 °C (c = 343 m/s).
constexpr double kSpeedOfSound = 343.0;     // m/s
constexpr double kIncompressibleMach = 0.3; // density changes below ~5 %
void rule_gas_conveys(const Params& p, const SceneParams& s) {
  if (has_gas(s) && s.inlet.mass_flux > 0 && !(s.gas.inlet_velocity > 0))
    p.fail("gas.inlet_velocity",
           fmt::format("0 m/s with an inlet of particles (inlet.mass_flux = {:g} kg/(m^2 s)): no "
                       "gas conveys them; give the superficial gas velocity (the paper's bends: "
                       "11.9 and 16 m/s)",
                       s.inlet.mass_flux));
}
void rule_gas_incompressible(const Params& p, const SceneParams& s) {
  const double u = s.gas.inlet_velocity, limit = kIncompressibleMach * kSpeedOfSound;
  if (has_gas(s) && u > limit)
    p.fail("gas.inlet_velocity",
           fmt::format("{:g} m/s is Mach {:.2g} in air at 20 °C: the gas solver is "
                       "incompressible, valid to Mach {:g} ({:.0f} m/s)",
                       u, u / kSpeedOfSound, kIncompressibleMach, limit));
}

const std::array rules{
    SceneRule{"dem_dt", "dem.dt <= scene.duration.", &rule_dem_dt},
    SceneRule{"segments_need_diameter", "[[geometry.segment]] needs geometry.diameter.",
              &rule_segments_need_diameter},
    SceneRule{"pipe_needs_segment", "geometry.diameter needs at least one [[geometry.segment]].",
              &rule_pipe_needs_segment},
    SceneRule{"segment_keys",
              "A bend needs bend_radius, angle and turn and no length; a straight leg needs "
              "length and none of the bend keys.",
              &rule_segment_keys},
    SceneRule{"inlet_needs_pipe", "inlet.mass_flux > 0 needs a pipe (geometry.*).",
              &rule_inlet_needs_pipe},
    SceneRule{"inlet_sizes",
              "inlet.size_distribution's keys: \"single\" inlet.particle_radius; \"list\" "
              "[[inlet.size_class]] with mass fractions summing to 1 (within 1e-3); "
              "\"rosin_rammler\" inlet.rosin_rammler_diameter and _spread, min_diameter < "
              "max_diameter. No key of another distribution.",
              &rule_inlet_sizes},
    SceneRule{"inlet_particle_fits",
              "With an inlet, the largest inserted diameter < geometry.diameter / 2.",
              &rule_inlet_particle_fits},
    SceneRule{"probes_need_bend",
              "[[probe]] needs a pipe with a bend (stations are measured from its exit).",
              &rule_probes_need_bend},
    SceneRule{"gas_needs_pipe", "gas.model other than \"none\" needs a pipe.",
              &rule_gas_needs_pipe},
    SceneRule{"gas_cell_fits", "gas.cell_size <= geometry.diameter / 4.", &rule_gas_cell_fits},
    SceneRule{"gas_dt", "gas.dt <= scene.duration (with gas).", &rule_gas_dt},
    SceneRule{"gas_conveys", "With gas and an inlet of particles, gas.inlet_velocity > 0.",
              &rule_gas_conveys},
    SceneRule{"gas_incompressible",
              "With gas, gas.inlet_velocity <= 103 m/s: Mach 0.3 in air at 20 °C (the gas "
              "solver is incompressible).",
              &rule_gas_incompressible},
    SceneRule{"nothing_to_simulate", "A scene needs particles, an inlet or a gas phase.",
              &rule_nothing},
    SceneRule{"gas_dt_multiple", "With gas and particles, gas.dt is a whole multiple of dem.dt.",
              &rule_gas_dt_multiple},
    SceneRule{"refresh_divides",
              "With gas and particles, coupling.refresh_steps divides gas.dt / dem.dt.",
              &rule_refresh_divides},
    SceneRule{"monitor_needs_particle", "output.monitor needs a particle to follow.",
              &rule_monitor_needs_particle},
    SceneRule{"monitor_plane",
              "output.monitor_plane_point and output.monitor_plane_normal go together.",
              &rule_monitor_plane},
};

} // namespace

std::span<const SceneRule> scene_rules() {
  return rules;
}
void check_scene_rules(const Params& params) {
  const SceneParams typed = typed_parameters(params);
  for (const auto& r : rules)
    r.check(params, typed);
}

} // namespace elbow
