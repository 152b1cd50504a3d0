// SPDX-License-Identifier: MIT
#include "engine/scene/scene_keys.hpp"
#include "engine/scene/params.hpp"
#include <array>
#include <cmath>
#include <fmt/format.h>

namespace elbow {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

KeySpec typed(std::string_view name, KeyType type, std::string_view unit, std::string_view def,
              std::string_view desc) {
  KeySpec k;
  k.name = name;
  k.type = type;
  k.unit = unit;
  k.default_value = def;
  k.description = desc;
  return k;
}
KeySpec real(std::string_view name, std::string_view unit, std::string_view def, double lo,
             double hi, bool lo_ex, bool hi_ex, std::string_view desc) {
  KeySpec k = typed(name, KeyType::real, unit, def, desc);
  k.min = lo;
  k.max = hi;
  k.min_exclusive = lo_ex;
  k.max_exclusive = hi_ex;
  return k;
}
KeySpec positive(std::string_view name, std::string_view unit, std::string_view def,
                 std::string_view desc) {
  return real(name, unit, def, 0.0, inf, true, false, desc);
}
KeySpec non_negative(std::string_view name, std::string_view unit, std::string_view def,
                     std::string_view desc) {
  return real(name, unit, def, 0.0, inf, false, false, desc);
}
KeySpec integer(std::string_view name, std::string_view def, double lo, double hi,
                std::string_view desc) {
  KeySpec k = typed(name, KeyType::integer, "-", def, desc);
  k.min = lo;
  k.max = hi;
  return k;
}
KeySpec choice(std::string_view name, std::string_view def, std::string_view choices,
               std::string_view desc) {
  KeySpec k = typed(name, KeyType::choice, "-", def, desc);
  k.choices = choices;
  return k;
}
KeySpec optional(KeySpec k) {
  k.optional = true;
  return k;
}
KeySpec nonzero(KeySpec k) {
  k.nonzero = true;
  return k;
}
// A key that `--restart` lets change: it changes no physics of the saved state.
KeySpec restart_safe(KeySpec k) {
  k.restart_safe = true;
  return k;
}
KeySpec takes_auto(KeySpec k) {
  k.takes_auto = true;
  return k;
}

// Material keys (Du et al. 2015, Tables 3-4). Walls use the same six keys.
#define ELBOW_MATERIAL_KEYS(prefix, what)                                                          \
  positive(prefix ".density", "kg/m^3", "1123", "Density of the " what "."),                       \
      positive(prefix ".shear_modulus", "Pa", "1e7",                                               \
               "Shear modulus G; Young's modulus is E = 2(1+nu)G (Table 1)."),                     \
      real(prefix ".poisson", "-", "0.3", -1.0, 0.5, true, true, "Poisson ratio nu."),             \
      real(prefix ".restitution", "-", "0.4", 0.0, 1.0, true, false,                               \
           "Coefficient of restitution e; the pair value is the mean of both materials."),         \
      non_negative(prefix ".friction", "-", "0.3", "Static (Coulomb) friction mu_s."),             \
      non_negative(prefix ".rolling_friction", "-", "0.005",                                       \
                   "Rolling friction mu_r of the constant directional torque model.")

const std::array keys{
    restart_safe(typed("scene.name", KeyType::text, "-", "\"\"", "Name written into outputs.")),
    restart_safe(positive("scene.duration", "s", "1.0", "Simulated time.")),
    typed("scene.gravity", KeyType::vec3, "m/s^2", "[0.0, 0.0, -9.81]", "Gravity vector."),
    integer("scene.seed", "1", 0, 9.007199254740992e15, "Seed of every random draw."),
    positive("dem.dt", "s", "5e-6", "DEM time step."),
    choice("dem.contact_model", "\"hertz_mindlin\"", "hertz_mindlin|linear_spring_dashpot",
           "Contact law: Hertz-Mindlin with EDEM-style damping (the paper's), or a linear "
           "spring-dashpot whose stiffness reaches Hertz's peak overlap at the impact speed "
           "of `elbow check` (docs/dem.md)."),
    typed("dem.pair_contacts", KeyType::boolean, "-", "true",
          "Compute particle-particle contacts (false: no broadphase is scheduled)."),
    restart_safe(typed("dem.allow_unstable", KeyType::boolean, "-", "false",
                       "Run even when `elbow check` finds the time step unstable (for "
                       "demonstrations).")),
    restart_safe(integer("dem.serial_below", "8192", 0, 1e12,
                         "Particle loops over fewer particles run serially (waking a second "
                         "thread costs more below this); results do not depend on it.")),
    restart_safe(integer("dem.parallel_grain", "1024", 1, 1e12,
                         "Particles per task of a parallel particle loop; results do not "
                         "depend on it.")),
    restart_safe(real("dem.skin_ratio", "-", "1.0", 0.0, 10.0, false, false,
                      "Largest neighbour-list skin as a fraction of the largest radius. Each "
                      "particle may move an allowance of up to half of it before the list is "
                      "rebuilt; results do not depend on it (2.0 in the shipped dilute lines).")),
    restart_safe(integer("dem.skin_steps", "40", 0, 1e9,
                         "A particle's allowance covers this many steps at its speed at the build "
                         "(within [1/10, 1] of the largest); 0 gives every particle the largest. "
                         "Results do not depend on it.")),
    integer("dem.reorder_interval", "2000", 0, 1e12,
            "Steps between reorderings of particle storage by cell (0 = never)."),
    real("dem.overlap_warning", "-", "0.2", 0.0, 1.0, true, false,
         "Overlap / smaller radius above which a contact counts as excessive: the stability "
         "guard counts such contact-steps and reports the worst, and `elbow check` warns when "
         "the elastic Hertz overlap at the impact speed exceeds it. The paper's G = 1e7 Pa "
         "reaches 0.14 at 7 m/s (Fig. 1)."),
    ELBOW_MATERIAL_KEYS("material.particle", "particles"),
    ELBOW_MATERIAL_KEYS("material.wall", "walls"),
    optional(typed("particles.file", KeyType::text, "-", "",
                   "Initial particles from a CSV file (header: x, y, z, vx, vy, vz, radius; "
                   "optional wx, wy, wz, id) or an Elbow HDF5 snapshot (.h5); relative to the "
                   "scene file.")),
    typed("particle", KeyType::table_array, "-", "",
          "Explicit initial particles, one [[particle]] table each."),
    typed("particle[].position", KeyType::vec3, "m", "", "Centre position."),
    typed("particle[].velocity", KeyType::vec3, "m/s", "[0.0, 0.0, 0.0]", "Initial velocity."),
    typed("particle[].angular_velocity", KeyType::vec3, "rad/s", "[0.0, 0.0, 0.0]",
          "Initial angular velocity."),
    positive("particle[].radius", "m", "", "Radius."),
    optional(positive("geometry.diameter", "m", "",
                      "Pipe diameter D; with [[geometry.segment]] it defines the pipe walls.")),
    typed("geometry.inlet_point", KeyType::vec3, "m", "[0.0, 0.0, 0.0]",
          "Centre of the pipe's inlet face."),
    nonzero(typed("geometry.inlet_axis", KeyType::vec3, "-", "[1.0, 0.0, 0.0]",
                  "Flow direction at the inlet face.")),
    typed("geometry.segment", KeyType::table_array, "-", "",
          "Pipe pieces from inlet to outlet, one [[geometry.segment]] table each."),
    choice("geometry.segment[].kind", "", "straight|bend", "A straight leg or a bend."),
    optional(positive("geometry.segment[].length", "m", "", "Leg length (straight).")),
    optional(positive("geometry.segment[].bend_radius", "m", "",
                      "Centreline radius R of a bend (R/D = 1 in the paper).")),
    optional(real("geometry.segment[].angle", "deg", "", 0.0, 180.0, true, false,
                  "Turning angle of a bend.")),
    optional(nonzero(typed("geometry.segment[].turn", KeyType::vec3, "-", "",
                           "Direction the bend turns the axis towards (perpendicular to it)."))),
    non_negative("inlet.mass_flux", "kg/(m^2 s)", "0",
                 "Solids mass flux G_s inserted over the inlet face (0: no inlet)."),
    positive("inlet.particle_radius", "m", "0.0015",
             "Radius of inserted particles (inlet.size_distribution = \"single\")."),
    choice("inlet.size_distribution", "\"single\"", "single|list|rosin_rammler",
           "Sizes of inserted particles: one (inlet.particle_radius), the diameters of "
           "[[inlet.size_class]] with their mass fractions, or Rosin-Rammler (docs/dem.md, "
           "\"Size distributions\")."),
    typed("inlet.size_class", KeyType::table_array, "-", "",
          "Listed sizes (inlet.size_distribution = \"list\"), one [[inlet.size_class]] table "
          "each; their mass fractions sum to 1."),
    positive("inlet.size_class[].diameter", "m", "", "Particle diameter of the class."),
    real("inlet.size_class[].mass_fraction", "-", "", 0.0, 1.0, true, false,
         "The class's share of the solids mass."),
    optional(positive("inlet.rosin_rammler_diameter", "m", "",
                      "Rosin-Rammler d': the diameter with 1/e (36.8 %) of the mass coarser, "
                      "R(d) = exp(-(d/d')^n).")),
    optional(positive("inlet.rosin_rammler_spread", "-", "",
                      "Rosin-Rammler spread n (larger: narrower).")),
    optional(positive("inlet.min_diameter", "m", "",
                      "Rosin-Rammler: smallest diameter inserted (default: the one with 1 % of "
                      "the mass finer).")),
    optional(positive("inlet.max_diameter", "m", "",
                      "Rosin-Rammler: largest diameter inserted (default: the one with 1 % of "
                      "the mass coarser).")),
    integer("inlet.size_classes", "5", 1, 50,
            "Rosin-Rammler: classes of equal mass the sizes are counted in (summary, probes)."),
    non_negative("inlet.velocity", "m/s", "7.0",
                 "Speed of inserted particles along the inlet axis."),
    non_negative("inlet.start", "s", "0", "Time the inlet opens."),
    optional(positive("inlet.end", "s", "", "Time the inlet closes (default: never).")),
    typed("probe", KeyType::table_array, "-", "",
          "Cross-section probes downstream of a bend, one [[probe]] table each."),
    typed("probe[].name", KeyType::text, "-", "\"\"",
          "Label (default: sD and the station, e.g. sD3)."),
    non_negative("probe[].station", "-", "",
                 "Distance downstream of the exit of bend `probe[].bend` along the centreline, in "
                 "pipe diameters: on the leg after it, or further, past later bends."),
    integer("probe[].bend", "0", 0, 1000,
            "The bend the station is measured from, counted along the pipe from 1; 0: the last "
            "bend. The probe's inner and outer wall are that bend's."),
    takes_auto(non_negative(
        "probe[].t_start", "s", "0",
        "Start of the averaging window; \"auto\": when the particles in the pipe and the outlet "
        "flux are steady (docs/outputs.md, \"Probes\").")),
    optional(
        positive("probe[].t_end", "s", "", "End of the averaging window (default: end of run).")),
    integer("probe[].bins", "10", 1, 1000, "Bins from the inner (0) to the outer (1) wall."),
    integer("probe[].map_bins", "0", 0, 200,
            "Bins per side of a 2D cross-section map (0: no map)."),
    choice("gas.model", "\"none\"", "none|simplified|traditional",
           "Gas phase: none (DEM only), simplified (volume fraction left out of the gas "
           "equations) or traditional (Du et al. 2015, eqs. 1-4)."),
    positive("gas.density", "kg/m^3", "1.225", "Gas density rho_g."),
    positive("gas.viscosity", "Pa s", "1.8e-5", "Gas dynamic viscosity mu_g."),
    non_negative("gas.inlet_velocity", "m/s", "11.9", "Bulk gas velocity at the inlet face."),
    positive("gas.dt", "s", "5e-4",
             "Gas time step (a whole multiple of dem.dt when particles move)."),
    positive("gas.cell_size", "m", "0.005", "Edge of the cubic gas cells."),
    choice("gas.turbulence", "\"mixing_length\"", "mixing_length|k_epsilon|laminar",
           "Turbulence model: algebraic mixing length (the fast option), standard k-epsilon "
           "(resolves the bend's secondary flow; docs/gas.md), both with wall functions, or "
           "none."),
    choice("gas.inlet_profile", "\"uniform\"", "uniform|developed",
           "Inlet velocity profile: uniform, or fully developed turbulent (1/7 power law)."),
    real("gas.inlet_turbulence_intensity", "-", "0.05", 0.0, 1.0, true, false,
         "k-epsilon: inlet turbulence intensity I, k = 1.5 (I U)^2."),
    positive("gas.inlet_length_scale", "m", "0.0035",
             "k-epsilon: inlet turbulence length scale l, epsilon = C_mu^0.75 k^1.5 / l "
             "(0.07 D of the 50 mm pipe)."),
    positive("gas.tolerance", "-", "1e-4",
             "Pressure solve tolerance: max |div u| h / U_inlet per cell."),
    integer("gas.max_iterations", "200", 1, 100000, "Most conjugate-gradient iterations per step."),
    choice(
        "coupling.drag_law", "\"schiller_naumann\"", "schiller_naumann|di_felice",
        "Gas-particle drag: Schiller-Naumann with the 0.44 plateau above Re = 1000, or Di Felice "
        "(1994) with its voidage function."),
    real("coupling.eps_floor", "-", "0.3", 0.0, 1.0, true, true,
         "Traditional model: the gas volume fraction is clamped to at least this (each clamp "
         "is counted in the summary)."),
    integer("coupling.refresh_steps", "10", 1, 1e6,
            "DEM sub-steps between evaluations of the gas state at the particles (1: every "
            "sub-step); the drag is recomputed every sub-step. Divides the sub-steps per gas "
            "step."),
    typed("coupling.overlap", KeyType::boolean, "-", "false",
          "Run the gas step beside the DEM sub-steps on a second core, with the particle "
          "reaction one gas step old (docs/coupling.md gives its measured effect)."),
    restart_safe(integer("coupling.serial_below", "256", 0, 1e12,
                         "The coupling's particle loops over fewer particles run serially; "
                         "results do not depend on it.")),
    typed("wall", KeyType::table_array, "-", "",
          "Flat two-sided walls (infinite planes), one [[wall]] table each."),
    typed("wall[].point", KeyType::vec3, "m", "", "A point on the plane."),
    nonzero(typed("wall[].normal", KeyType::vec3, "-", "", "Plane normal (any length).")),
    typed("wall[].name", KeyType::text, "-", "\"\"", "Label used in diagnostics."),
    non_negative(
        "wear.start", "s", "0",
        "Wall impacts from this time on are counted for the wear outputs (docs/outputs.md, "
        "\"Wall wear\"); set it past the start-up, as a probe's window."),
    positive("wear.flow_stress", "Pa", "2.4e9",
             "Finnie's erosion model: the wall's plastic flow stress p (Finnie 1960 found 350,000-"
             "400,000 psi for steel)."),
    positive("wear.vickers_hardness", "GPa", "1.0",
             "Oka's erosion model: the wall's Vickers hardness Hv (carbon steel 0.54-1.18)."),
    positive("wear.oka_wear_constant", "-", "3",
             "Oka's erosion model: the lumped hardness constant W (carbon steel 3, stainless "
             "steel 10)."),
    restart_safe(non_negative("output.snapshot_interval", "s", "0",
                              "Time between HDF5 particle snapshots; 0 writes the first and last "
                              "only.")),
    typed("output.monitor", KeyType::boolean, "-", "false",
          "Record every wall collision of particle 0 (impact and energy studies)."),
    optional(typed("output.monitor_plane_point", KeyType::vec3, "m", "",
                   "Point of the plane at whose crossings particle 0's speed is sampled.")),
    optional(nonzero(typed("output.monitor_plane_normal", KeyType::vec3, "-", "",
                           "Normal of the speed-sampling plane."))),
    restart_safe(non_negative("check.impact_speed", "m/s", "0",
                              "Largest expected impact speed for `elbow check`; 0 takes the "
                              "largest initial particle speed.")),
};
#undef ELBOW_MATERIAL_KEYS

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", v);
}

} // namespace

std::span<const KeySpec> scene_keys() {
  return keys;
}
const KeySpec* find_key(std::string_view name) {
  for (const auto& k : keys)
    if (k.name == name) return &k;
  return nullptr;
}

std::string_view key_type_name(KeyType t) {
  switch (t) {
  case KeyType::real:
    return "number";
  case KeyType::integer:
    return "integer";
  case KeyType::boolean:
    return "boolean";
  case KeyType::text:
    return "string";
  case KeyType::vec3:
    return "array of 3 numbers";
  case KeyType::choice:
    return "string";
  case KeyType::table_array:
    return "array of tables";
  }
  return "?";
}

std::string describe_range(const KeySpec& k) {
  if (k.type == KeyType::choice) return fmt::format("one of {}", k.choices);
  if (k.type != KeyType::real && k.type != KeyType::integer) return k.nonzero ? "non-zero" : "";
  if (k.takes_auto) {
    KeySpec numbers = k;
    numbers.takes_auto = false;
    return describe_range(numbers) + " or \"auto\"";
  }
  const bool has_lo = !std::isinf(k.min), has_hi = !std::isinf(k.max);
  if (!has_lo && !has_hi) return "";
  if (has_lo && has_hi)
    return fmt::format("{}{}, {}{}", k.min_exclusive ? "(" : "[", format_number(k.min),
                       format_number(k.max), k.max_exclusive ? ")" : "]");
  if (has_lo) return fmt::format("{} {}", k.min_exclusive ? ">" : ">=", format_number(k.min));
  return fmt::format("{} {}", k.max_exclusive ? "<" : "<=", format_number(k.max));
}

std::string scene_keys_markdown() {
  std::string out =
      "# Scene keys\n\n"
      "Generated by `elbow keys` from the one declaration in engine/scene/scene_keys.cpp; a test\n"
      "keeps this page in sync. A key with no default is required, unless marked optional.\n"
      "`name[]` keys belong to each table of an array of tables (`[[name]]`); on the command\n"
      "line `--set` names one table by its number from 0, e.g. `--set probe[0].t_start=0.2`\n"
      "for the first `[[probe]]`.\n\n"
      "| key | type | unit | default | range | description |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& k : keys) {
    std::string def(k.default_value);
    if (def.empty())
      def = k.optional ? "(optional)" : (k.type == KeyType::table_array ? "" : "(required)");
    out += fmt::format("| `{}` | {} | {} | {} | {} | {}{} |\n", k.name, key_type_name(k.type),
                       k.unit, def, describe_range(k), k.description,
                       k.restart_safe ? " May change on `--restart`." : "");
  }
  out += "\n## Rules between keys\n\nChecked after the keys themselves; each is reported at the "
         "key to change.\n\n";
  for (const auto& r : scene_rules())
    out += fmt::format("- {}\n", r.description);
  return out;
}

std::string scene_keys_text(std::string_view prefix) {
  std::string p(prefix);
  if (p.size() > 2 && p.substr(p.size() - 2) == "[]") p.resize(p.size() - 2);
  std::string out;
  for (const auto& k : keys) {
    const std::string_view n = k.name;
    const bool match =
        n == p || n.substr(0, p.size() + 1) == p + "." || n.substr(0, p.size() + 3) == p + "[].";
    if (!match) continue;
    std::string def(k.default_value);
    if (def.empty())
      def = k.optional ? "optional" : (k.type == KeyType::table_array ? "" : "required");
    else
      def = "default " + def;
    std::string facts(key_type_name(k.type));
    if (k.unit != "-") facts += fmt::format(", {}", k.unit);
    if (!def.empty()) facts += ", " + def;
    if (const std::string range = describe_range(k); !range.empty()) facts += ", " + range;
    out += fmt::format("{}  ({})\n    {}\n", n, facts, k.description);
  }
  return out;
}

} // namespace elbow
