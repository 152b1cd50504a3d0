// SPDX-License-Identifier: MIT
// The stability guard during a run (issue 10, "Stability"): each case a scene that goes
// wrong in a known way, run with dem.allow_unstable = true past `elbow check`'s refusal, and
// the detection asserted (what the guard counts, and the line it prints).
#include "components/particle_rows.hpp"
#include "engine/app/exit_codes.hpp"
#include "engine/io/snapshot_writer.hpp"
#include "systems/stability_guard.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <nlohmann/json.hpp>

using namespace elbow;

namespace {
bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
struct Run {
  test::CliResult cli;
  nlohmann::json summary;
};
Run run(const std::string& scene, const std::string& set, const std::string& tag) {
  const std::string out = test::temp_dir(tag) + "/run";
  Run r;
  r.cli = test::run_elbow(
      fmt::format("run '{}' --quiet --out '{}' {}", test::source_path(scene), out, set));
  r.summary = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  return r;
}
} // namespace

TEST_CASE("guard: G = 1e9 at dt = 5e-6 s in the closed elastic energy test: energy grows") {
  // 5 steps per collision (check: unstable). Energy (kinetic + rotational + potential) cannot
  // grow in a closed elastic scene; at the allowed step it stays within 1e-4 (README: speed
  // error 0.0086 % at C = 1), here it grows by ~3 %: above the 1 % the guard reports.
  const auto r =
      run("scenes/energy_test.toml", "--set dem.dt=5e-6 --set dem.allow_unstable=true", "e9");
  CAPTURE(r.cli.output);
  CHECK(r.cli.exit_code == exit_ok);
  CHECK(r.summary["stability"]["energy_growth"].get<double>() > 0.01);
  CHECK(has(r.cli.output,
            "warning: energy grew by 3.04 % of the kinetic energy in a closed elastic scene"));
  // The allowed step: no growth above round-off and phase noise (speed error 0.0086 %).
  const auto ok = run("scenes/energy_test.toml", "", "e9ok");
  CHECK(ok.summary["stability"]["energy_growth"].get<double>() < 1e-3);
  CHECK_FALSE(has(ok.cli.output, "energy grew"));
}

TEST_CASE("guard: G = 1e3 at 1 m/s passes through the wall: counted as an escape") {
  // Elastic Hertz overlap 1.57 radii (check: unstable); with e = 0.4 the centre still
  // reaches the floor and crosses it, and the two-sided wall pushes it on through.
  const auto r =
      run("scenes/wall_impact.toml",
          "--set material.particle.shear_modulus=1e3 --set material.wall.shear_modulus=1e3 "
          "--set dem.dt=1e-6 --set scene.duration=0.02 --set dem.allow_unstable=true",
          "e3");
  CAPTURE(r.cli.output);
  CHECK(r.summary["stability"]["escapes"] == 1);
  CHECK(r.summary["particles"]["escaped"] == 1);
  CHECK(has(r.cli.output, "warning: 1 particle centre(s) crossed a wall"));
  CHECK(r.summary["stability"]["worst_overlap"]["where"] == "floor");
}

TEST_CASE("guard: an impact at 30 m/s on G = 1e7 overlaps beyond the limit, worst case reported") {
  // Elastic Hertz overlap 0.60 radii at 30 m/s (check: warning); with e = 0.4 the run
  // measures 0.44 radii, above dem.overlap_warning = 0.2: counted per contact-step, with the
  // worst (particle, wall, time) reported.
  const auto r =
      run("scenes/wall_impact.toml", "--set 'particle[0].velocity=[0.0, 0.0, -30.0]'", "v30");
  CAPTURE(r.cli.output);
  CHECK(r.cli.exit_code == exit_ok);
  const auto& worst = r.summary["stability"]["worst_overlap"];
  CHECK(worst["ratio"].get<double>() == doctest::Approx(0.4435).epsilon(2e-3));
  CHECK(worst["where"] == "floor");
  CHECK(worst["particle_id"] == 0);
  CHECK(r.summary["stability"]["overlap_warnings"].get<int>() > 100);
  CHECK(has(r.cli.output, "warning: overlap above 10 % of the diameter (dem.overlap_warning) in "));
  CHECK(has(r.cli.output, "worst 22.2 % (particle 0 on floor at t = 5.64e-05 s"));
  // The summary records what the check predicted from that speed.
  CHECK(r.summary["timestep"]["impact_speed"] == 30.0);
  CHECK(r.summary["timestep"]["impact_speed_from"] == "largest initial particle speed");
  CHECK(r.summary["timestep"]["predicted_overlap_ratio"].get<double>() ==
        doctest::Approx(0.60).epsilon(0.01));
  // At 1 m/s (the shipped scene) nothing is reported.
  const auto ok = run("scenes/wall_impact.toml", "", "v1");
  CHECK(ok.summary["stability"]["overlap_warnings"] == 0);
  CHECK(ok.summary["stability"]["warnings"].empty());
}

TEST_CASE("guard: a blow-up is stopped before NaN, the good snapshots kept, exit 3") {
  // G = 1e9 at dt = 2e-4 s: the first step puts the particle 0.9 mm into the wall and it
  // leaves at ~6 km/s, beyond the runaway speed (100 m/s here). With snapshots every 1e-4 s
  // nothing after t = 0 is good, so particles.h5 keeps just that, and it reads back finite.
  const std::string out = test::temp_dir("blowup") + "/run";
  const auto r = test::run_elbow(
      fmt::format("run '{}' --quiet --out '{}' --set dem.dt=2e-4 --set scene.duration=0.01 "
                  "--set material.particle.shear_modulus=1e9 --set material.wall.shear_modulus=1e9 "
                  "--set dem.allow_unstable=true --set output.snapshot_interval=1e-4",
                  test::source_path("scenes/energy_test.toml"), out));
  CAPTURE(r.output);
  CHECK(r.exit_code == exit_unstable);
  CHECK(has(r.output, "above the runaway speed 100 m/s"));
  CHECK(has(r.output, "particles.h5 keeps the snapshots before the blow-up"));
  const auto s = nlohmann::json::parse(test::read_file(out + "/summary.json"));
  CHECK(s["status"] == "unstable");
  CHECK(s["stability"]["nan"] == 0);
  const SnapshotData d = read_snapshot(out + "/particles.h5");
  REQUIRE(d.velocity.size() == 3);
  for (double v : d.velocity)
    CHECK(std::isfinite(v));
  CHECK(d.velocity[2] == 7.0); // the initial state
}

TEST_CASE("guard: NaN or Inf in any particle component is fatal and located") {
  // The guard itself on hand-made components: a NaN angular velocity (a component the
  // position and velocity tests would miss) and an Inf position.
  for (int which : {0, 1}) {
    ParticleState state;
    ParticleProperties props;
    for (std::uint64_t id = 0; id < 3; ++id)
      append_particle(state, props, id, Vec3(0.01 * double(id), 0, 0), Vec3(1, 0, 0), Vec3::Zero(),
                      1e-3, 1000.0, 0);
    if (which == 0) state.angular_velocity.y[1] = std::numeric_limits<double>::quiet_NaN();
    if (which == 1) state.position.z[2] = std::numeric_limits<double>::infinity();
    WallContacts wc;
    WallForces wf;
    ContactForces cf;
    FluidForces ff;
    ParticleGasState gs;
    fit_particle_rows(ParticleRows{std::tie(state, props, wc, wf, cf, ff, gs)});
    NeighbourList nl;
    Walls walls;
    DemSettings settings;
    DemClock clock;
    clock.step = 7;
    Diagnostics d;
    stability_guard(state, props, wc, nl, walls, settings, clock, d);
    CHECK(d.fatal);
    CHECK(d.nan_count == 1);
    REQUIRE(d.events.size() == 1);
    CHECK(d.events[0].kind == "nan");
    CHECK(d.events[0].particle_id == std::uint64_t(which == 0 ? 1 : 2));
    CHECK(has(d.fatal_reason, fmt::format("particle {}, step 7", which == 0 ? 1 : 2)));
  }
}
