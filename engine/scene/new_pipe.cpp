// SPDX-License-Identifier: MIT
#include "engine/scene/new_pipe.hpp"
#include "components/pipe_geometry.hpp"
#include "engine/scene/params.hpp"
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace elbow {

namespace {

const Vec3 kUp{0.0, 0.0, 1.0}; // against the default gravity [0, 0, -9.81]

std::string num(double x) {
  if (std::abs(x) < 1e-12) x = 0.0; // no "-0" or 6e-17 from a projection
  std::string s = fmt::format("{:.12g}", x);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}
std::string vec(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", num(v.x()), num(v.y()), num(v.z()));
}

[[noreturn]] void fail(const std::string& flag, const std::string& value, const std::string& what) {
  throw InputError(fmt::format("{} {}: {}", flag, value, what));
}

double number(const std::string& flag, const std::string& value, const std::string& text,
              const char* what) {
  double x = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x))
    fail(flag, value, fmt::format("{} '{}' is not a finite number", what, text));
  return x;
}

// +x, -x, ..., or up/down (against/along gravity).
std::optional<Vec3> absolute_direction(const std::string& word) {
  if (word == "up") return kUp;
  if (word == "down") return -kUp;
  if (word.size() == 2 && (word[0] == '+' || word[0] == '-') && word[1] >= 'x' && word[1] <= 'z') {
    Vec3 v = Vec3::Zero();
    v[word[1] - 'x'] = word[0] == '+' ? 1.0 : -1.0;
    return v;
  }
  return std::nullopt;
}

const char* kDirections = "up, down, left, right, +x, -x, +y, -y, +z or -z";

// The turn of a bend typed as DIRECTION for a pipe arriving along `axis`.
Vec3 turn_towards(const std::string& flag, const std::string& value, const std::string& word,
                  const Vec3& axis) {
  Vec3 target;
  if (word == "left" || word == "right") {
    const Vec3 side = kUp.cross(axis); // left, seen from above looking downstream
    if (side.norm() < 1e-9)
      fail(flag, value,
           fmt::format("left and right are not defined where the pipe runs vertically "
                       "(axis {}); name the direction: +x, -x, +y or -y",
                       vec(axis)));
    target = word == "left" ? side : Vec3(-side);
  } else if (auto d = absolute_direction(word)) {
    target = *d;
  } else {
    fail(flag, value, fmt::format("'{}' is not a direction: use {}", word, kDirections));
  }
  const Vec3 turn = target - target.dot(axis) * axis;
  if (turn.norm() < 1e-9)
    fail(flag, value,
         fmt::format("the pipe already runs {} there (axis {}): a bend must turn it "
                     "towards a direction across it",
                     target.dot(axis) > 0 ? "that way" : "the opposite way", vec(axis)));
  return turn.normalized();
}

// One --leg or --bend as typed, turning from `axis`; `word`: the bend's direction word.
PipeSegmentSpec parse_piece(const std::string& flag, const std::string& value, double diameter,
                            const Vec3& axis, std::string& word) {
  PipeSegmentSpec spec;
  if (flag == "--leg") {
    spec.length = number(flag, value, value, "length");
    if (spec.length <= 0) fail(flag, value, "a leg's length must be positive (metres)");
    return spec;
  }
  std::vector<std::string> parts;
  for (std::size_t a = 0, b = 0; a <= value.size(); a = b + 1) {
    b = std::min(value.find(':', a), value.size());
    parts.push_back(value.substr(a, b - a));
  }
  if (parts.size() > 3) fail(flag, value, "expected DIRECTION[:RADIUS[:ANGLE]], e.g. up:0.05:90");
  word = parts[0];
  spec.kind = PipeSegmentSpec::Kind::bend;
  spec.bend_radius = parts.size() > 1 ? number(flag, value, parts[1], "radius") : diameter;
  const double degrees = parts.size() > 2 ? number(flag, value, parts[2], "angle") : 90.0;
  if (spec.bend_radius <= 0.5 * diameter)
    fail(flag, value,
         fmt::format("bend radius {:g} m must exceed the pipe radius {:g} m", spec.bend_radius,
                     0.5 * diameter));
  if (!(degrees > 0 && degrees <= 180))
    fail(flag, value, fmt::format("angle {:g} must be in (0, 180] degrees", degrees));
  spec.angle = degrees * std::numbers::pi / 180.0;
  spec.turn = turn_towards(flag, value, word, axis);
  return spec;
}

// The pipe's pieces as [[geometry.segment]] tables, with the pipe's length and bend count.
struct PipeRoute {
  std::string segments;
  double total_length = 0; // m, along the centreline
  int bends = 0;
};

PipeRoute route_of(const NewPipeOptions& o, const Vec3& inlet) {
  PipeRoute route;
  std::vector<PipeSegmentSpec> built;
  Vec3 axis = inlet;
  for (std::size_t k = 0; k < o.pieces.size(); ++k) {
    const auto& [flag, value] = o.pieces[k];
    std::string word;
    const PipeSegmentSpec spec = parse_piece(flag, value, o.diameter, axis, word);
    built.push_back(spec);
    PipeSystem pipe;
    // (the whole pipe's length, for the gas flush time, once the last piece is in)
    try {
      pipe = build_pipe(o.diameter, Vec3::Zero(), inlet, built, 0);
    } catch (const std::invalid_argument& e) {
      fail(flag, value, e.what());
    }
    if (spec.kind == PipeSegmentSpec::Kind::straight) {
      route.segments += fmt::format("\n# piece {}: straight leg along {}\n[[geometry.segment]]\n"
                                    "kind = \"straight\"\nlength = {}\n",
                                    k + 1, vec(axis), num(spec.length));
    } else {
      const double degrees = spec.angle * 180.0 / std::numbers::pi;
      route.segments +=
          fmt::format("\n# piece {}: bend {} by {:g} deg, axis {} -> {}\n[[geometry.segment]]\n"
                      "kind = \"bend\"\nbend_radius = {}\nangle = {}\nturn = {}\n",
                      k + 1, word, degrees, vec(axis), vec(pipe.outlet_axis), num(spec.bend_radius),
                      num(degrees), vec(spec.turn));
      ++route.bends;
    }
    axis = pipe.outlet_axis;
    route.total_length = pipe.total_length;
  }
  return route;
}

// [gas] (and [coupling] with gas): dry, or the shipped bends' tuning (docs/cases.md): cells
// of D/10 (the paper's 5 mm at D = 50 mm), a developed inlet profile, the gas step beside the
// DEM sub-steps, the gas state refreshed every 25 sub-steps.
std::string gas_tables(const NewPipeOptions& o) {
  std::string t = fmt::format("\n[gas]\nmodel = \"{}\"", o.gas);
  if (o.gas == "none")
    return t + "          # dry run; \"simplified\" or \"traditional\" adds the gas phase\n";
  t += fmt::format(
      "\ninlet_velocity = {}\ncell_size = {}\ndt = 5e-4\n"
      "inlet_profile = \"developed\"  # the fully developed pipe profile at the inlet\n",
      num(o.gas_velocity), num(o.diameter / 10));
  t += "\n[coupling]            # docs/coupling.md\n"
       "refresh_steps = 25     # DEM sub-steps between gas-state evaluations\n"
       "overlap = true        # the gas step beside the DEM sub-steps (one gas step of lag)\n";
  return t;
}

} // namespace

std::string new_pipe_scene(const NewPipeOptions& o) {
  if (!(std::isfinite(o.diameter) && o.diameter > 0))
    fail("--diameter", num(o.diameter), "must be a positive number of metres");
  const auto inlet = absolute_direction(o.inlet_axis);
  if (!inlet)
    fail("--inlet-axis", o.inlet_axis, fmt::format("use {}", "up, down, +x, -x, +y, -y, +z or -z"));
  if (o.pieces.empty())
    throw InputError(
        "elbow new pipe: give the pipe's pieces in order, e.g. --leg 0.5 --bend up --leg 1.0");
  const PipeRoute route = route_of(o, *inlet);
  if (!o.probes.empty() && route.bends == 0)
    fail("--probe", num(o.probes.front()), "probes are placed after a bend; the pipe has none");
  if (!(o.duration > 0)) fail("--duration", num(o.duration), "must be positive (seconds)");
  if (o.gas != "none" && o.gas != "simplified" && o.gas != "traditional")
    fail("--gas", o.gas, "use none, simplified or traditional");

  // The probes' window: as given; else with gas a third of the run (the shipped bends'
  // 1 s of 3 s), dry from the start.
  const double probe_start =
      o.probe_start >= 0 ? o.probe_start : (o.gas != "none" ? o.duration / 3 : 0.0);
  std::string t;
  t += fmt::format("# Written by: {}\n", o.command_line);
  t += "# Every key is described by `elbow keys` (docs/scene_keys.md); unset keys take the\n"
       "# paper's values (Du et al. 2015, Table 4). Check it with `elbow check`, run it with\n"
       "# `elbow run`.\n\n";
  t += fmt::format("[scene]\nname = \"{}\"\nduration = {}\ngravity = [0.0, 0.0, -9.81]\n\n", o.name,
                   num(o.duration));
  t += "[dem]\ndt = 5e-6              # the paper's step; `elbow check` says how it compares\n\n";
  t +=
      fmt::format("[output]\nsnapshot_interval = {}  # s between particle snapshots (ParaView)\n\n",
                  num(o.duration / 20));
  t += fmt::format("[geometry]\ndiameter = {}\ninlet_point = [0.0, 0.0, 0.0]\ninlet_axis = {}\n",
                   num(o.diameter), vec(*inlet));
  t += route.segments;
  t += fmt::format(
      "\n[inlet]\nmass_flux = {}         # solids mass flux G_s, kg/(m^2 s); 0: no particles\n"
      "particle_radius = {}\nvelocity = {}          # m/s along the inlet axis\n",
      num(o.mass_flux), num(o.particle_radius), num(o.particle_velocity));
  if (o.gas !=
      "none") // the gas develops first: one flush of the pipe, at most a quarter of the run
    t += fmt::format(
        "start = {:.3g}            # s: the inlet opens after one gas flush of the pipe\n",
        std::min(route.total_length / std::max(o.gas_velocity, 1e-9), 0.25 * o.duration));
  t += gas_tables(o);
  for (double station : o.probes)
    t += fmt::format(
        "\n[[probe]]\nstation = {}       # pipe diameters after the last bend's exit\n"
        "t_start = {}       # start of the averaging window, s{}\n",
        num(station), num(probe_start),
        o.probe_start < 0 && o.gas != "none" ? " (a third of the run: the start-up left out)" : "");
  return t;
}

} // namespace elbow
