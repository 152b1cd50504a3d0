// SPDX-License-Identifier: MIT
// A corpus of broken inputs fed to the scene parser through the real command line
// (`elbow graph`, which loads, validates and builds the scene without running it): wrong
// types, missing sections, NaN/Inf, huge numbers, negative sizes, unknown and duplicate
// keys, non-UTF-8 bytes, empty files, broken particle CSV and HDF5 files. Each must give
// exit 2 and one line naming the file (and the line, where the mistake has one), within a
// time limit (no hang), never a crash. scripts/run_tests.sh also runs this under ASan/UBSan.
#include "engine/app/exit_codes.hpp"
#include "tests/support.hpp"
#include <algorithm>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <string>
#include <vector>

using namespace elbow;

namespace {

// A valid scene: one particle over a floor, a pipe-free DEM run (line numbers matter below).
const std::string base = R"([scene]
duration = 1e-4
gravity = [0.0, 0.0, -9.81]
[dem]
dt = 1e-7
[material.particle]
shear_modulus = 1e7
[[particle]]
position = [0.0, 0.0, 0.0021]
velocity = [0.0, 0.0, -1.0]
radius = 0.002
[[wall]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE_MESSAGE(at != std::string::npos, from);
  return s.replace(at, from.size(), to);
}

struct Case {
  std::string name;                   // file name in the corpus folder
  std::string scene;                  // scene text
  std::string expected;               // a fragment of the message ("{file}" = the scene path)
  std::string extra_file, extra_text; // a particle file beside the scene
};

std::vector<Case> corpus() {
  std::vector<Case> c;
  auto scene = [&](std::string name, std::string text, std::string expected) {
    c.push_back({std::move(name), std::move(text), std::move(expected), "", ""});
  };
  // Wrong types (line 2: scene.duration, line 5: dem.dt, line 11: particle radius).
  scene("type_string.toml", replace(base, "duration = 1e-4", "duration = \"long\""),
        "{file}:2: scene.duration: expected a number, got a string");
  scene("type_bool.toml", replace(base, "dt = 1e-7", "dt = true"),
        "{file}:5: dem.dt: expected a number");
  scene("type_table.toml", replace(base, "dt = 1e-7", "dt = {a = 1}"),
        "{file}:5: dem.dt: expected a number");
  scene("type_array.toml", replace(base, "dt = 1e-7", "dt = [1e-7]"),
        "{file}:5: dem.dt: expected a number");
  scene("type_date.toml", replace(base, "dt = 1e-7", "dt = 1979-05-27"),
        "{file}:5: dem.dt: expected a number");
  scene("type_vec_short.toml",
        replace(base, "gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, -9.81]"),
        "{file}:3: scene.gravity: expected an array of 3 numbers");
  scene("type_vec_strings.toml",
        replace(base, "gravity = [0.0, 0.0, -9.81]", "gravity = [\"a\", 0.0, 1.0]"),
        "{file}:3: scene.gravity: expected a number");
  scene("type_vec_nested.toml",
        replace(base, "gravity = [0.0, 0.0, -9.81]", "gravity = [[0.0], 0.0, 1.0]"),
        "{file}:3: scene.gravity: expected a number");
  scene("type_seed.toml", replace(base, "duration = 1e-4", "duration = 1e-4\nseed = 1.5"),
        "{file}:3: scene.seed: expected an integer");
  scene("type_bool_key.toml", replace(base, "[dem]", "[dem]\npair_contacts = 1"),
        "{file}:5: dem.pair_contacts: expected true or false");
  scene("type_choice.toml", base + "[gas]\nmodel = \"turbulent\"\n",
        "{file}:16: gas.model: 'turbulent' is not one of");
  scene("type_particle_table.toml", replace(base, "[[particle]]", "particle = 3\n[[notparticle]]"),
        "{file}:8: material.particle.particle: unknown key");
  scene("type_section_value.toml", replace(base, "[dem]\ndt = 1e-7", "dem = 5"),
        "{file}:4: scene.dem: unknown key");
  // Missing sections and keys.
  scene("missing_position.toml", replace(base, "position = [0.0, 0.0, 0.0021]\n", ""),
        "{file}:8: particle[0].position: required key is missing");
  scene("missing_radius.toml", replace(base, "radius = 0.002\n", ""),
        "{file}:8: particle[0].radius: required key is missing");
  scene("missing_wall_normal.toml", replace(base, "normal = [0.0, 0.0, 1.0]\n", ""),
        "{file}:12: wall[0].normal: required key is missing");
  scene("missing_everything.toml", "[scene]\nduration = 1.0\n",
        "{file}:2: scene.duration: nothing to simulate");
  scene("empty.toml", "", "{file}: scene.duration: nothing to simulate");
  scene("only_comment.toml", "# nothing here\n", "{file}: scene.duration: nothing to simulate");
  scene("segment_without_diameter.toml",
        base + "[[geometry.segment]]\nkind = \"straight\"\nlength = 0.1\n",
        "{file}: geometry.diameter: [[geometry.segment]] needs geometry.diameter");
  scene("bend_without_radius.toml",
        base + "[geometry]\ndiameter = 0.05\n[[geometry.segment]]\nkind = \"bend\"\nangle = "
               "90.0\nturn = [0.0, 0.0, 1.0]\n",
        "{file}:18: geometry.segment[0].kind: a bend needs geometry.segment[0].bend_radius");
  scene("straight_with_angle.toml",
        base + "[geometry]\ndiameter = 0.05\n[[geometry.segment]]\nkind = \"straight\"\nlength = "
               "0.1\nangle = 3.0\n",
        "{file}:20: geometry.segment[0].angle: not used by a straight leg");
  scene("monitor_plane_half.toml",
        base + "[output]\nmonitor = true\nmonitor_plane_point = [0.0, 0.0, 0.01]\n",
        "{file}:17: output.monitor_plane_point: output.monitor_plane_point and "
        "output.monitor_plane_normal go together");
  // NaN / Inf and huge numbers.
  scene("nan.toml", replace(base, "dt = 1e-7", "dt = nan"),
        "{file}:5: dem.dt: value must be finite");
  scene("inf.toml", replace(base, "dt = 1e-7", "dt = inf"),
        "{file}:5: dem.dt: value must be finite");
  scene("minus_inf.toml", replace(base, "duration = 1e-4", "duration = -inf"),
        "{file}:2: scene.duration: value must be finite");
  scene("nan_string.toml", replace(base, "dt = 1e-7", "dt = \"NaN\""),
        "{file}:5: dem.dt: expected a number, got a string");
  scene("inf_string.toml", replace(base, "dt = 1e-7", "dt = \"Infinity\""),
        "{file}:5: dem.dt: expected a number, got a string");
  scene("nan_vector.toml",
        replace(base, "velocity = [0.0, 0.0, -1.0]", "velocity = [0.0, nan, -1.0]"),
        "{file}:10: particle[0].velocity: component must be finite");
  scene("huge_float.toml", replace(base, "dt = 1e-7", "dt = 1e400"), "{file}:5: ");
  scene("huge_integer.toml",
        replace(base, "duration = 1e-4", "duration = 1e-4\nseed = 99999999999999999999999"),
        "{file}:3: ");
  scene("seed_negative.toml", replace(base, "duration = 1e-4", "duration = 1e-4\nseed = -1"),
        "{file}:3: scene.seed: -1 is out of range");
  scene("skin_steps_float.toml", replace(base, "dt = 1e-7", "dt = 1e-7\nskin_steps = 1e3"),
        "{file}:6: dem.skin_steps: expected an integer, got a number");
  scene("grain_zero.toml", replace(base, "dt = 1e-7", "dt = 1e-7\nparallel_grain = 0"),
        "{file}:6: dem.parallel_grain: 0 is out of range");
  scene("huge_exponent_vector.toml",
        replace(base, "velocity = [0.0, 0.0, -1.0]", "velocity = [0.0, 0.0, -1e999]"),
        "{file}:10: ");
  // Negative and zero sizes.
  scene("negative_radius.toml", replace(base, "radius = 0.002", "radius = -0.002"),
        "{file}:11: particle[0].radius: -0.002 is out of range: must be > 0");
  scene("zero_radius.toml", replace(base, "radius = 0.002", "radius = 0"),
        "{file}:11: particle[0].radius: 0 is out of range");
  scene("negative_dt.toml", replace(base, "dt = 1e-7", "dt = -1e-7"),
        "{file}:5: dem.dt: -1e-07 is out of range");
  scene("negative_duration.toml", replace(base, "duration = 1e-4", "duration = -1"),
        "{file}:2: scene.duration: -1 is out of range");
  scene("negative_density.toml", replace(base, "shear_modulus = 1e7", "density = -5.0"),
        "{file}:7: material.particle.density: -5 is out of range");
  scene("poisson_half.toml", replace(base, "shear_modulus = 1e7", "poisson = 0.5"),
        "{file}:7: material.particle.poisson: 0.5 is out of range");
  scene("zero_normal.toml", replace(base, "normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]"),
        "{file}:14: wall[0].normal: must not be the zero vector");
  scene("dt_over_duration.toml", replace(base, "dt = 1e-7", "dt = 1e-3"),
        "{file}:5: dem.dt: 0.001 s exceeds scene.duration");
  // Unknown keys and sections.
  scene("unknown_key.toml", replace(base, "dt = 1e-7", "dt = 1e-7\nstep = 2"),
        "{file}:6: dem.step: unknown key");
  scene("misspelt_key.toml", replace(base, "duration = 1e-4", "duraton = 1e-4"),
        "{file}:2: scene.duraton: unknown key (did you mean scene.duration?)");
  scene("unknown_section.toml", base + "[inlett]\nmass_flux = 3.0\n",
        "{file}:15: inlett: unknown section [inlett] (did you mean [inlet]?)");
  scene("unknown_in_array.toml",
        replace(base, "radius = 0.002", "radius = 0.002\ncolour = \"red\""),
        "{file}:12: particle[0].colour: unknown key");
  // Duplicate keys and tables, and TOML syntax errors.
  scene("duplicate_key.toml", replace(base, "dt = 1e-7", "dt = 1e-7\ndt = 2e-7"),
        "{file}:6: parse error");
  scene("duplicate_table.toml", base + "[dem]\ndt = 2e-7\n", "{file}:15: parse error");
  scene("unclosed_string.toml", replace(base, "[dem]", "[dem]\nname = \"open"),
        "{file}:5: parse error");
  scene("unclosed_array.toml", replace(base, "gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0,"),
        "{file}:");
  scene("bare_word.toml", replace(base, "dt = 1e-7", "dt = fast"), "{file}:5: parse error");
  scene("no_value.toml", replace(base, "dt = 1e-7", "dt ="), "{file}:5: parse error");
  scene("binary_garbage.toml", std::string("\x00\x01\x02\xff\xfe", 5), "{file}:1: parse error");
  // Non-UTF-8 bytes in a string, a comment and a key.
  scene("overlong_utf8.toml",
        replace(base, "duration = 1e-4", "duration = 1e-4\nname = \"\xc0\xaf\""),
        "{file}:3: parse error");
  scene("latin1_value.toml", replace(base, "[dem]", "[dem]\n# caf\xe9\n"), "{file}:5: parse error");
  scene("latin1_name.toml", replace(base, "duration = 1e-4", "duration = 1e-4\nname = \"caf\xe9\""),
        "{file}:3: parse error");
  scene("latin1_key.toml", replace(base, "dt = 1e-7", "d\xe9 = 1e-7"), "{file}:5: parse error");
  scene("bom_twice.toml", "\xef\xbb\xbf\xef\xbb\xbf" + base, "{file}:1: parse error");

  // Broken particle files beside the scene (particles.file, relative to it).
  auto with_file = [&](std::string name, std::string file, std::string text, std::string expected) {
    const std::string s = replace(base,
                                  "[[particle]]\nposition = [0.0, 0.0, 0.0021]\nvelocity = [0.0, "
                                  "0.0, -1.0]\nradius = 0.002\n",
                                  fmt::format("[particles]\nfile = \"{}\"\n", file));
    c.push_back({std::move(name), s, std::move(expected), std::move(file), std::move(text)});
  };
  const std::string header = "x,y,z,vx,vy,vz,radius\n";
  with_file("csv_empty.toml", "empty.csv", "", "empty.csv: empty particle file");
  with_file("csv_header_only_missing.toml", "h.csv", "x,y,z\n",
            "h.csv:1: vx: required column is missing");
  with_file("csv_unknown_column.toml", "u.csv", "x,y,z,vx,vy,vz,radius,mass\n",
            "u.csv:1: mass: unknown column");
  with_file("csv_duplicate_column.toml", "d.csv", "x,x,y,z,vx,vy,vz,radius\n",
            "d.csv:1: x: duplicate column");
  with_file("csv_short_row.toml", "s.csv", header + "0,0,0.01,0,0\n", "s.csv:2: row has 5 values");
  with_file("csv_long_row.toml", "l.csv", header + "0,0,0.01,0,0,0,0.001,7\n",
            "l.csv:2: row has 8 values");
  with_file("csv_text.toml", "t.csv", header + "0,zero,0.01,0,0,0,0.001\n",
            "t.csv:2: y: 'zero' is not a finite number");
  with_file("csv_nan.toml", "n.csv", header + "0,0,nan,0,0,0,0.001\n",
            "n.csv:2: z: 'nan' is not a finite number");
  with_file("csv_inf.toml", "i.csv", header + "0,0,0.01,inf,0,0,0.001\n",
            "i.csv:2: vx: 'inf' is not a finite number");
  with_file("csv_huge.toml", "g.csv", header + "0,0,1e999,0,0,0,0.001\n",
            "g.csv:2: z: '1e999' is not a finite number");
  with_file("csv_negative_radius.toml", "r.csv", header + "0,0,0.01,0,0,0,-0.001\n",
            "r.csv:2: radius: -0.001 must be > 0");
  with_file("csv_binary.toml", "b.csv", header + std::string("\xff\xfe\x00\x01,1,2,3,4,5,6\n", 15),
            "b.csv:2: ");
  with_file("csv_missing.toml", "absent.csv", "", "absent.csv: cannot open particle file");
  with_file("h5_text.toml", "text.h5", "not an hdf5 file\n", "text.h5: not a readable HDF5 file");
  with_file("h5_empty.toml", "empty.h5", "", "empty.h5: not a readable HDF5 file");
  c.back().extra_text = "";
  // (missing.h5 and truncated/foreign HDF5 files are added by the test from a real snapshot.)
  return c;
}

} // namespace

TEST_CASE(
    "the broken-input corpus: every input is refused in one line with exit 2, never a crash") {
  const std::string dir = test::temp_dir("corpus");
  std::vector<Case> cases = corpus();
  // HDF5 particle files: a real snapshot file cut short, and one without /snapshots.
  const auto run =
      test::run_elbow(fmt::format("run '{}' --quiet --out '{}/snap' --set scene.duration=1e-5",
                                  test::source_path("scenes/wall_impact.toml"), dir));
  REQUIRE_MESSAGE(run.exit_code == 0, run.output);
  const std::string snap = test::read_file(dir + "/snap/particles.h5");
  const std::string ckpt_base = replace(
      base,
      "[[particle]]\nposition = [0.0, 0.0, 0.0021]\nvelocity = [0.0, 0.0, -1.0]\nradius = 0.002\n",
      "[particles]\nfile = \"FILE\"\n");
  cases.push_back({"h5_truncated.toml", replace(ckpt_base, "FILE", "cut.h5"),
                   "cut.h5: not a readable HDF5 file", "cut.h5", snap.substr(0, snap.size() / 3)});
  cases.push_back(
      {"h5_missing.toml", replace(ckpt_base, "FILE", "nothere.h5"), "nothere.h5", "", ""});
  REQUIRE(cases.size() >= 50);
  for (const Case& k : cases) {
    const std::string path = dir + "/" + k.name;
    std::ofstream(path, std::ios::binary) << k.scene;
    if (!k.extra_file.empty() && k.extra_file.find("absent") == std::string::npos &&
        k.extra_file != "nothere.h5")
      std::ofstream(dir + "/" + k.extra_file, std::ios::binary) << k.extra_text;
    // `timeout` turns a hang into exit 124; a crash would be a signal (exit -1 here).
    const auto r = test::run_elbow(fmt::format("graph '{}'", path), 60);
    std::string expected = k.expected;
    if (const auto at = expected.find("{file}"); at != std::string::npos)
      expected.replace(at, 6, path);
    CAPTURE(k.name);
    CAPTURE(r.output);
    CHECK(r.exit_code == exit_bad_input);
    CHECK(r.output.find(expected) != std::string::npos);
    CHECK(r.output.rfind("elbow: ", 0) == 0);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  }
}

TEST_CASE("--set forms: every malformed key or index is refused in one line with exit 2") {
  // The reference pages write `particle[].radius` ("each table"); an override names one
  // table by its number. Each malformed form must name the accepted one, never crash
  // (the 20-digit index once escaped as an uncaught std::out_of_range from stoul).
  const std::string dir = test::temp_dir("setforms");
  const std::string path = dir + "/base.toml";
  std::ofstream(path) << base;
  const std::string accepted = "as particle[0].radius (the first table)";
  const std::vector<std::pair<std::string, std::string>> forms = {
      {"particle[].radius=0.001", accepted},
      {"particle[x].radius=0.001", accepted},
      {"particle[-1].radius=0.001", accepted},
      {"particle[+1].radius=0.001", accepted},
      {"particle[1e0].radius=0.001", accepted},
      {"particle[ 0].radius=0.001", "a key has no spaces inside"},
      {"particle[0.radius=0.001", accepted},
      {"particle[0]x.radius=0.001", accepted},
      {"particle[99999999999999999999].radius=0.001", accepted},
      {"particle[1].radius=0.001", "there is no [[particle]] table number 1"},
      {"particle[0].radius[0]=0.001", "malformed key"},
      {"wall[].normal=[0,0,1]", "as wall[0].normal (the first table)"},
      {"geometry.segment[].length=2", "as geometry.segment[0].length (the first table)"},
      {"particle[0]..radius=1", "malformed key"},
      {".dem.dt=1e-7", "malformed key"},
      {"=1", "expected key=value"},
      {"dem.dt", "expected key=value"},
      {"dem.dt=", "dem.dt: expected a number"},
  };
  for (const auto& [form, expected] : forms) {
    const auto r = test::run_elbow(fmt::format("graph '{}' --set '{}'", path, form), 60);
    CAPTURE(form);
    CAPTURE(r.output);
    CHECK(r.exit_code == exit_bad_input);
    CHECK(r.output.find(expected) != std::string::npos);
    CHECK(r.output.find("internal error") == std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  }
  // The accepted form takes effect (the first particle's radius, as `graph` reports it
  // valid: exit 0).
  const auto ok =
      test::run_elbow(fmt::format("graph '{}' --set 'particle[0].radius=0.0015'", path));
  CAPTURE(ok.output);
  CHECK(ok.exit_code == 0);
}
