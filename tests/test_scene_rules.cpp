// SPDX-License-Identifier: MIT
// The rules between keys (engine/scene/scene_keys.cpp, scene_rules()): each broken rule gives
// its one-line message at the key to change, and every declared rule has a case here (a
// new rule without a test fails the last check).
#include "engine/scene/params.hpp"
#include "engine/scene/scene_keys.hpp"
#include "tests/support.hpp"
#include <doctest/doctest.h>
#include <fstream>
#include <set>

using namespace elbow;

namespace {
const std::string particle = "[[particle]]\nposition = [0.0, 0.0, 0.01]\nradius = 0.002\n";
const std::string pipe_scene =
    "[geometry]\ndiameter = 0.05\n[[geometry.segment]]\nkind = \"straight\"\n"
    "length = 0.1\n[[geometry.segment]]\nkind = \"bend\"\nbend_radius = 0.05\n"
    "angle = 90.0\nturn = [0.0, 0.0, 1.0]\n[[geometry.segment]]\n"
    "kind = \"straight\"\nlength = 0.2\n";
struct RuleCase {
  const char* rule;
  std::string scene;
  std::string expected; // "{file}" = the scene path
};
} // namespace

TEST_CASE("each rule between keys gives its message at the key to change") {
  const std::vector<RuleCase> cases{
      {"dem_dt", "[scene]\nduration = 1e-6\n[dem]\ndt = 1e-5\n" + particle,
       "{file}:4: dem.dt: 1e-05 s exceeds scene.duration = 1e-06 s"},
      {"segments_need_diameter",
       particle + "[[geometry.segment]]\nkind = \"straight\"\nlength = 0.1\n",
       "{file}: geometry.diameter: [[geometry.segment]] needs geometry.diameter"},
      {"pipe_needs_segment", particle + "[geometry]\ndiameter = 0.05\n",
       "{file}:5: geometry.diameter: the pipe needs at least one [[geometry.segment]]"},
      {"segment_keys",
       particle +
           "[geometry]\ndiameter = 0.05\n[[geometry.segment]]\nkind = \"bend\"\nangle = 90.0\n"
           "turn = [0.0, 0.0, 1.0]\n",
       "{file}:7: geometry.segment[0].kind: a bend needs geometry.segment[0].bend_radius"},
      {"segment_keys",
       particle + "[geometry]\ndiameter = 0.05\n[[geometry.segment]]\nkind = \"straight\"\n"
                  "length = 0.1\nturn = [0.0, 0.0, 1.0]\n",
       "{file}:9: geometry.segment[0].turn: not used by a straight leg"},
      {"segment_keys",
       particle + "[geometry]\ndiameter = 0.05\n[[geometry.segment]]\nkind = \"straight\"\n",
       "{file}:7: geometry.segment[0].kind: a straight leg needs geometry.segment[0].length"},
      {"inlet_needs_pipe", "[inlet]\nmass_flux = 30.0\n" + particle,
       "{file}:2: inlet.mass_flux: an inlet needs a pipe (geometry.*)"},
      {"inlet_particle_fits", pipe_scene + "[inlet]\nmass_flux = 30.0\nparticle_radius = 0.0125\n",
       "{file}:16: inlet.particle_radius: must be less than a quarter of the pipe diameter"},
      {"inlet_particle_fits",
       pipe_scene + "[inlet]\nmass_flux = 30.0\nsize_distribution = \"list\"\n"
                    "[[inlet.size_class]]\ndiameter = 0.002\nmass_fraction = 0.5\n"
                    "[[inlet.size_class]]\ndiameter = 0.03\nmass_fraction = 0.5\n",
       "{file}:21: inlet.size_class[1].diameter: the largest particle, 0.03 m across, must be "
       "less than half the pipe diameter"},
      {"inlet_sizes",
       pipe_scene + "[inlet]\nmass_flux = 30.0\nsize_distribution = \"list\"\n"
                    "[[inlet.size_class]]\ndiameter = 0.002\nmass_fraction = 0.5\n"
                    "[[inlet.size_class]]\ndiameter = 0.003\nmass_fraction = 0.4\n",
       "{file}:19: inlet.size_class[0].mass_fraction: the 2 classes' mass fractions sum to 0.9, "
       "not 1"},
      {"inlet_sizes", pipe_scene + "[inlet]\nmass_flux = 30.0\nsize_distribution = \"list\"\n",
       "{file}:16: inlet.size_distribution: \"list\" needs [[inlet.size_class]] tables "
       "(diameter, mass_fraction)"},
      {"inlet_sizes",
       pipe_scene + "[inlet]\nmass_flux = 30.0\nsize_distribution = \"rosin_rammler\"\n"
                    "particle_radius = 0.001\nrosin_rammler_diameter = 0.003\n"
                    "rosin_rammler_spread = 3.0\n",
       "{file}:17: inlet.particle_radius: not used with inlet.size_distribution = "
       "\"rosin_rammler\""},
      {"inlet_sizes",
       pipe_scene + "[inlet]\nmass_flux = 30.0\nsize_distribution = \"rosin_rammler\"\n"
                    "rosin_rammler_diameter = 0.003\n",
       "{file}:16: inlet.size_distribution: \"rosin_rammler\" needs inlet.rosin_rammler_spread"},
      {"inlet_sizes", pipe_scene + "[inlet]\nmass_flux = 30.0\nrosin_rammler_diameter = 0.003\n",
       "{file}:16: inlet.rosin_rammler_diameter: not used with inlet.size_distribution = "
       "\"single\""},
      {"inlet_sizes",
       pipe_scene + "[inlet]\nmass_flux = 30.0\nsize_distribution = \"rosin_rammler\"\n"
                    "rosin_rammler_diameter = 0.003\nrosin_rammler_spread = 3.0\n"
                    "min_diameter = 0.01\n",
       "{file}:19: inlet.min_diameter: the sizes run from 0.01 to 0.00499118 m: "
       "inlet.min_diameter must be below inlet.max_diameter"},
      {"probes_need_bend", particle + "[[probe]]\nstation = 1.0\n",
       "{file}:5: probe[0].station: probes need a pipe (geometry.*)"},
      {"probes_need_bend",
       particle +
           "[geometry]\ndiameter = 0.05\n[[geometry.segment]]\nkind = \"straight\"\nlength = 0.1\n"
           "[[probe]]\nstation = 1.0\n",
       "{file}:10: probe[0].station: probes are placed downstream of a bend; the pipe has none"},
      {"gas_needs_pipe", particle + "[gas]\nmodel = \"simplified\"\n",
       "{file}:5: gas.model: a gas phase needs a pipe (geometry.*)"},
      {"gas_cell_fits", pipe_scene + "[gas]\nmodel = \"simplified\"\ncell_size = 0.02\n",
       "{file}:16: gas.cell_size: 0.02 m is too coarse: use at most D/4 = 0.0125 m"},
      {"gas_dt",
       "[scene]\nduration = 1e-4\n" + pipe_scene + "[gas]\nmodel = \"simplified\"\ndt = 1e-3\n",
       "{file}:18: gas.dt: 0.001 s exceeds scene.duration = 0.0001 s"},
      {"gas_conveys",
       pipe_scene +
           "[gas]\nmodel = \"simplified\"\ninlet_velocity = 0.0\n[inlet]\nmass_flux = 30.0\n",
       "{file}:16: gas.inlet_velocity: 0 m/s with an inlet of particles (inlet.mass_flux = 30 "
       "kg/(m^2 s)): no gas conveys them"},
      {"gas_incompressible", pipe_scene + "[gas]\nmodel = \"simplified\"\ninlet_velocity = 200.0\n",
       "{file}:16: gas.inlet_velocity: 200 m/s is Mach 0.58 in air at 20 °C: the gas solver is "
       "incompressible, valid to Mach 0.3 (103 m/s)"},
      {"nothing_to_simulate", "[scene]\nduration = 1.0\n",
       "{file}:2: scene.duration: nothing to simulate: no particles, no inlet"},
      {"gas_dt_multiple",
       pipe_scene + "[gas]\nmodel = \"simplified\"\ndt = 5e-4\n[dem]\ndt = 3e-6\n" + particle,
       "{file}:16: gas.dt: 0.0005 s must be a whole multiple of dem.dt = 3e-06 s"},
      {"refresh_divides",
       pipe_scene +
           "[gas]\nmodel = \"simplified\"\ndt = 5e-4\n[dem]\ndt = 5e-6\n[coupling]\n"
           "refresh_steps = 7\n" +
           particle,
       "{file}:20: coupling.refresh_steps: 7 must divide the 100 DEM sub-steps per gas step"},
      {"monitor_needs_particle",
       pipe_scene + "[inlet]\nmass_flux = 30.0\n[output]\nmonitor = true\n",
       "{file}:17: output.monitor: needs at least one [[particle]] to follow"},
      {"monitor_plane",
       particle + "[output]\nmonitor = true\nmonitor_plane_normal = [0.0, 0.0, 1.0]\n",
       "{file}:6: output.monitor_plane_normal: output.monitor_plane_point and "
       "output.monitor_plane_normal go together"},
  };
  std::set<std::string> tested;
  for (const auto& c : cases) {
    const std::string path = test::write_temp_file(std::string(c.rule) + ".toml", c.scene);
    std::string expected = c.expected;
    expected.replace(expected.find("{file}"), 6, path);
    const std::string rule = c.rule;
    CAPTURE(rule);
    std::string message = "(no error)";
    try {
      Params::load(path, {});
    } catch (const InputError& e) {
      message = e.what();
    }
    CAPTURE(message);
    CHECK(message.rfind(expected, 0) == 0);
    CHECK(message.find('\n') == std::string::npos);
    tested.insert(c.rule);
  }
  for (const auto& r : scene_rules()) {
    CAPTURE(r.name);
    CHECK(tested.count(std::string(r.name)) == 1);
  }
  // A --set names itself as the place to change.
  const std::string path = test::write_temp_file("ok.toml", particle);
  try {
    Params::load(path, {"scene.duration=1e-9"});
    FAIL("accepted dem.dt > scene.duration");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find(path + ": dem.dt: 5e-06 s exceeds scene.duration = 1e-09 s") ==
          0);
  }
}
