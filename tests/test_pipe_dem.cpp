// SPDX-License-Identifier: MIT
// DEM in the analytic pipe (issue 3, "Done when" 1): rolling along a straight leg, a
// head-on impact on the bend's outer wall, insertion without overlaps, the achieved mass
// flux, outlet removal and escape counting, 1 vs 2 threads, reordering, probe binning.
// Scenes: tests/scenes/pipe_leg.toml, pipe_bend.toml, pipe_inlet.toml (Table 4 materials).
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "engine/run/summary.hpp"
#include "engine/scene/timestep_check.hpp"
#include "systems/hertz_mindlin.hpp"
#include "systems/probes.hpp"
#include "tests/support.hpp"
#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numbers>

using namespace elbow;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double pipe_radius = 0.025, g = 9.81;
constexpr double density = 1123.0, poisson = 0.3, shear = 1e7;

double sphere_mass(double r) {
  return density * 4.0 / 3.0 * pi * r * r * r;
}

// E* of a Table 4 particle against a Table 4 wall: 1/E* = 2 (1 - nu^2) / E, E = 2 (1 + nu) G.
double effective_youngs(double g_particle = shear, double g_wall = shear) {
  const double e_p = 2.0 * (1.0 + poisson) * g_particle, e_w = 2.0 * (1.0 + poisson) * g_wall;
  return 1.0 / ((1.0 - poisson * poisson) / e_p + (1.0 - poisson * poisson) / e_w);
}

std::string vec(double x, double y, double z) {
  return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", x, y, z);
}

// The summary as `elbow run` would write it, for a simulation driven by advance().
nlohmann::json summary_of(const Simulation& sim) {
  RunResult r;
  r.completed = true;
  r.steps = sim.world().get<DemClock>().step;
  r.simulated_time = sim.world().get<DemClock>().time;
  RunOptions o;
  o.progress = false;
  return make_summary(sim, r, o);
}

// Replaces `needle + from` by `needle + to` at the same offset (the one scene value that
// differs between two runs is recorded in the file's "elbow_config" attribute).
bool patch_setting(std::string& bytes, const std::string& needle, char from, char to) {
  const auto at = bytes.find(needle + from + "\n");
  if (at == std::string::npos || bytes.find(needle + from + "\n", at + 1) != std::string::npos)
    return false;
  bytes[at + needle.size()] = to;
  return true;
}

} // namespace

TEST_CASE("a particle rolling along the bottom of a straight pipe leg never escapes") {
  // A sphere (r = 1.5 mm) rolling without slip at 1 m/s along the bottom of a horizontal
  // leg (D = 0.05 m), gravity on, no inlet, for 1 s = 200,000 steps at the paper's dt.
  // It starts at the static Hertz overlap delta_s = (m g / k_n)^(2/3) (0.36 um, with the
  // engine's flat-wall k_n = (4/3) E* sqrt(r)), so nothing bounces. Its centre must stay
  // at R - r from the axis within [-delta_s, +3 delta_s]: the only departure allowed is the
  // elastic overlap, whose dynamic part (normal ringing, the rocking case's centripetal
  // load v^2/(R - r) = 1.7 m/s^2) stays well below twice the static one. A second run adds
  // 0.2 m/s across the pipe, so the sphere also rocks from side to side like a pendulum.
  const double r = 0.0015, v = 1.0;
  const double m = sphere_mass(r);
  const double delta_s = std::pow(m * g / hertz_stiffness(effective_youngs(), r), 2.0 / 3.0);
  const double lane = pipe_radius - r;
  for (double lateral : {0.0, 0.2}) {
    CAPTURE(lateral);
    Simulation sim(test::scene("tests/scenes/pipe_leg.toml",
                               {"particle[0].position=" + vec(0.2, 0.0, -(lane + delta_s)),
                                "particle[0].velocity=" + vec(v, lateral, 0.0),
                                "particle[0].angular_velocity=" + vec(0.0, v / r, 0.0)}));
    const auto& state = sim.world().get<ParticleState>();
    double lo = 1e300, hi = -1e300, y_max = 0;
    const std::uint64_t steps = std::uint64_t(std::llround(1.0 / 5e-6));
    for (std::uint64_t k = 0; k < steps; ++k) {
      REQUIRE(sim.advance(1));
      REQUIRE(state.size() == 1);
      const double y = state.position.y[0], z = state.position.z[0];
      const double dist = std::hypot(y, z);
      lo = std::min(lo, dist);
      hi = std::max(hi, dist);
      y_max = std::max(y_max, std::abs(y));
    }
    CHECK(lo >= lane - delta_s);
    CHECK(hi <= lane + 3.0 * delta_s);
    if (lateral == 0.0) {
      // Straight rolling: rolling friction mu_r = 0.005 takes (5/7) mu_r g t = 0.035 m/s
      // off in 1 s (5 %: the Hertz contact rings slightly; the lever arm is r - delta).
      CHECK(v - state.velocity.x[0] == doctest::Approx(5.0 / 7.0 * 0.005 * g).epsilon(0.05));
      CHECK(y_max < 1e-12); // and it stays on the bottom line
    }
    const auto s = summary_of(sim);
    CHECK(s["particles"]["escaped"] == 0);
    CHECK(s["stability"]["escapes"] == 0);
    CHECK(s["particles"]["final"] == 1);
    CHECK(s["particles"]["removed"] == 0);
  }
}

TEST_CASE(
    "a head-on impact on the bend's outer wall at 7 m/s rebounds with the Hertz restitution") {
  // No gravity. The particle (r = 1.5 mm) starts on the 45-degree radius of the bend, 1 mm
  // short of the outer wall, and moves outwards along that radius at 7 m/s: normal
  // incidence on the torus at its outer equator, where the wall normal is exactly radial.
  //
  // Curvature: the real contact is concave, with principal wall radii D/2 = 25 mm (tube)
  // and R + D/2 = 75 mm (bend); Hertz with those gives R* = 1/sqrt((1/r - 1/0.025)
  // (1/r - 1/0.075)) = 1.563 mm, 4.2 % above r. The engine (systems/wall_contact.cpp)
  // uses R* = r, the flat-wall value, with the overlap r - (distance to the closest wall
  // point). So the elastic overlap and duration are compared with the flat-wall Hertz
  // formulas (0.5 %; the concave R* would move both by -0.8 %, which this tolerance
  // notices), and the restitution with the target e: for this damping model e does not
  // depend on R*, m* or the impact speed at all, so the curvature cannot change it.
  //
  // Time step: the velocity-Verlet error in e is O(dt). At dt = 1e-7 s = 0.022 sqrt(m/k_n)
  // (~1,300 steps per contact) e is asked within 0.25 %; at the paper's 5e-6 s (C = 1.08,
  // ~26 steps per contact) within the 1 % (it is 0.7 % low).
  //
  // Rolling friction: the constant directional torque mu_r |F_n| r w/|w| acts on the
  // round-off spin and makes it chatter around zero (one step changes w by
  // mu_r F_n r dt / I ~ 0.1 rad/s at the peak force of 2 N at dt = 1e-7 s, 50x that at
  // 5e-6 s), which leaves a small spin and a sideways rebound of ~1e-6 (fine dt) and
  // ~5e-4 (paper dt) of the speed. So the exact straight-back check (1e-9) runs with
  // mu_r = 0, and with the paper's mu_r = 0.005 the rebound is required straight within
  // 1e-4 and 1e-3 rad.
  const double r = 0.0015, v = 7.0, m = sphere_mass(r);
  const Vec3 u(std::sqrt(0.5), 0.0, -std::sqrt(0.5)); // bend centre -> 45-degree point
  struct Case {
    double e, mu_r, dt, e_tolerance, straight;
  };
  for (const Case k : {Case{1.0, 0.0, 1e-7, 1e-4, 1e-9}, Case{0.4, 0.0, 1e-7, 0.0025, 1e-9},
                       Case{0.4, 0.005, 1e-7, 0.0025, 1e-4}, Case{0.4, 0.005, 5e-6, 0.01, 1e-3}}) {
    CAPTURE(k.e);
    CAPTURE(k.mu_r);
    CAPTURE(k.dt);
    Simulation sim(test::scene("tests/scenes/pipe_bend.toml",
                               {fmt::format("material.particle.restitution={}", k.e),
                                fmt::format("material.wall.restitution={}", k.e),
                                fmt::format("material.particle.rolling_friction={}", k.mu_r),
                                fmt::format("material.wall.rolling_friction={}", k.mu_r),
                                fmt::format("dem.dt={}", k.dt)}));
    // The scene's start point and velocity are the ones described above.
    const auto& state = sim.world().get<ParticleState>();
    const Vec3 centre(0.1, 0.0, 0.05);
    REQUIRE((state.position.get(0) - centre).norm() ==
            doctest::Approx(0.075 - r - 0.001).epsilon(1e-12));
    REQUIRE((state.velocity.get(0) - v * u).norm() < 1e-12);
    const double t_c = hertz_collision_time(m, r, effective_youngs(), v);
    REQUIRE(sim.advance(std::uint64_t(std::ceil((0.001 / v + 3.0 * t_c) / k.dt))));
    const auto& collisions = sim.world().get<ImpactMonitor>().collisions;
    REQUIRE(collisions.size() == 1);
    const Collision& c = collisions.front();
    REQUIRE(c.t_end > c.t_begin);
    CHECK(c.speed_in == doctest::Approx(v).epsilon(1e-12));
    if (k.e == 1.0) {
      CHECK(c.max_overlap ==
            doctest::Approx(hertz_max_overlap(m, r, effective_youngs(), v)).epsilon(0.005));
      CHECK(c.t_end - c.t_begin == doctest::Approx(t_c).epsilon(0.005));
    }
    CHECK(c.speed_out / c.speed_in == doctest::Approx(k.e).epsilon(k.e_tolerance));
    // It comes straight back along the radius (no tangential force at normal incidence).
    const Vec3 out = state.velocity.get(0);
    CHECK(out.dot(u) < 0.0);
    CHECK(out.cross(u).norm() < k.straight * out.norm());
    CHECK(state.angular_velocity.get(0).norm() * r < k.straight * out.norm());
    CHECK(sim.world().get<Diagnostics>().escapes == 0);
  }
}

TEST_CASE("insertion never creates an overlap with a particle or the wall") {
  // pipe_inlet.toml at 400 kg/(m^2 s) (13x the paper's H-V flux: about one particle every
  // 2.5 steps, into a face still crowded by the particles of the last ~85 steps), for
  // 0.03 s. Right after each step, every newly inserted particle (id above the previous
  // largest) must be clear of every other particle (|x_i - x_j| >= r_i + r_j) and of the
  // wall (signed distance <= -r): exactly, since nothing has moved it yet.
  Simulation sim(test::scene("tests/scenes/pipe_inlet.toml", {"inlet.mass_flux=400.0"}));
  const auto& state = sim.world().get<ParticleState>();
  const auto& props = sim.world().get<ParticleProperties>();
  const PipeSystem& pipe = *sim.world().get<Walls>().pipe;
  std::uint64_t next_id = sim.world().get<Inlet>().next_id;
  std::size_t inserted = 0, pair_violations = 0, wall_violations = 0;
  const std::uint64_t steps = std::uint64_t(std::llround(0.03 / 5e-6));
  for (std::uint64_t k = 0; k < steps; ++k) {
    REQUIRE(sim.advance(1));
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (props.id[i] < next_id) continue;
      ++inserted;
      const Vec3 x = state.position.get(i);
      if (pipe_signed_distance(pipe, x) > -props.radius[i]) ++wall_violations;
      for (std::size_t j = 0; j < state.size(); ++j) {
        if (j == i) continue;
        const double reach = props.radius[i] + props.radius[j];
        if ((state.position.get(j) - x).squaredNorm() < reach * reach) ++pair_violations;
      }
    }
    next_id = sim.world().get<Inlet>().next_id;
  }
  CHECK(inserted > 1000);
  CHECK(inserted == sim.world().get<ParticleCounts>().inserted);
  CHECK(pair_violations == 0);
  CHECK(wall_violations == 0);
  CHECK(sim.world().get<Inlet>().placement_retries > 0); // the stress did make draws fail
}

TEST_CASE("the achieved mass flux is the requested one over 0.5 s; the outlet removes and counts") {
  // The paper's H-V inlet (31.1 kg/(m^2 s), r = 1.4 mm, 7 m/s) into the short pipe for
  // 0.5 s. Independent number: G A T / m_p = 2365.3 particles; the inlet can only lag by
  // less than one particle, so the count is 2365 and the summary's achieved flux within
  // 2 % (the bound; the quantisation alone allows 0.05 %). The particles reach
  // the outlet within 0.1 s, so most have left by 0.5 s: every particle is accounted for
  // (inserted = removed + escaped + in the pipe), none escaped.
  Simulation sim(
      test::scene("tests/scenes/pipe_inlet.toml", {"inlet.mass_flux=31.1", "scene.duration=0.5"}));
  RunOptions options;
  options.progress = false;
  const RunResult result = run(sim, options);
  REQUIRE(result.completed);
  const auto& p = result.summary["particles"];
  const double area = pi * pipe_radius * pipe_radius;
  const double expected = 31.1 * area * 0.5 / sphere_mass(0.0014);
  CHECK(double(p["inserted"]) <= expected);
  CHECK(double(p["inserted"]) > expected - 1.0);
  CHECK(double(p["mass_flux_requested"]) == 31.1);
  CHECK(double(p["mass_flux_achieved"]) == doctest::Approx(31.1).epsilon(0.02));
  CHECK(double(p["mass_flux_achieved"]) ==
        doctest::Approx(double(p["inserted"]) * sphere_mass(0.0014) / (area * 0.5)).epsilon(1e-9));
  CHECK(int(p["removed_outlet"]) > 1000);
  CHECK(p["removed_inlet"] == 0);
  CHECK(p["escaped"] == 0);
  CHECK(result.summary["stability"]["escapes"] == 0);
  CHECK(int(p["inserted"]) == int(p["removed"]) + int(p["escaped"]) + int(p["final"]));
  CHECK(std::size_t(p["final"]) == sim.world().get<ParticleState>().size());
  // Nobody left in the pipe is past the outlet plane.
  const PipeSystem& pipe = *sim.world().get<Walls>().pipe;
  const auto& state = sim.world().get<ParticleState>();
  for (std::size_t i = 0; i < state.size(); ++i)
    CHECK((state.position.get(i) - pipe.outlet_point).dot(pipe.outlet_axis) <= 0.0);
}

TEST_CASE("the residence time is the coasting time from the inlet to the outlet face") {
  // Without gravity, particles inserted at 10 m/s along the axis of a straight 0.3 m leg
  // at a low flux (~7 cm apart: no collisions, no wall contact) coast to the outlet. They
  // enter with their centre at s0 in [r, r + v dt] and leave at the first step end past
  // the face, so each residence lies in [(L - r - v dt) / v, (L - r) / v + dt]: the mean
  // is checked against (L - r) / v within 2 dt (10 us of 29.9 ms), the spread below dt.
  // The leg's own particle leaves backwards through the inlet face and is not counted.
  const double r = 0.0014, v = 10.0, length = 0.3, dt = 5e-6;
  Simulation sim(test::scene(
      "tests/scenes/pipe_leg.toml",
      {"scene.gravity=[0.0, 0.0, 0.0]", "geometry.segment[0].length=0.3", "inlet.mass_flux=1.0",
       "inlet.particle_radius=0.0014", "inlet.velocity=10.0", "scene.duration=0.1",
       "particle[0].position=[0.005, 0.0, -0.0235]", "particle[0].velocity=[-1.0, 0.0, 0.0]"}));
  REQUIRE(sim.advance(std::uint64_t(std::llround(0.1 / dt))));
  const auto s = summary_of(sim);
  const auto& residence = s["particles"]["residence_time"];
  REQUIRE(int(residence["count"]) >= 5);
  CHECK(s["particles"]["removed_inlet"] == 1);
  CHECK(double(residence["mean"]) == doctest::Approx((length - r) / v).epsilon(2 * dt / 0.03));
  CHECK(double(residence["std"]) < dt);
  CHECK(double(residence["max"]) <= (length - r) / v + dt * 1.001);
}

TEST_CASE(
    "particles leaving through the open faces are removed; particles outside the pipe escape") {
  // One particle each in the straight 1.5 m leg (axis +x from x = 0), gravity on.
  const double r = 0.0015, lane = pipe_radius - r;
  auto run = [&](const std::vector<std::string>& overrides, double duration) {
    auto sim = std::make_unique<Simulation>(test::scene("tests/scenes/pipe_leg.toml", overrides));
    REQUIRE(sim->advance(std::uint64_t(std::llround(duration / 5e-6))));
    return sim;
  };
  SUBCASE("outlet: 1 cm before the outlet face at 1 m/s, removed within 0.02 s") {
    auto sim = run({"particle[0].position=" + vec(1.49, 0.0, -lane)}, 0.02);
    const auto& c = sim->world().get<ParticleCounts>();
    CHECK(sim->world().get<ParticleState>().size() == 0);
    CHECK(c.removed_outlet == 1);
    CHECK(c.removed_inlet == 0);
    CHECK(c.escaped == 0);
  }
  SUBCASE("inlet: moving backwards out of the open inlet face") {
    auto sim = run({"particle[0].position=" + vec(0.01, 0.0, -lane),
                    "particle[0].velocity=" + vec(-1.0, 0.0, 0.0)},
                   0.02);
    const auto& c = sim->world().get<ParticleCounts>();
    CHECK(sim->world().get<ParticleState>().size() == 0);
    CHECK(c.removed_inlet == 1);
    CHECK(c.removed_outlet == 0);
    CHECK(c.escaped == 0);
  }
  SUBCASE("outside: a particle placed 2 radii outside the wall is refused at load") {
    // Removing it later as "left the pipe through its wall" would blame the stiffness.
    CHECK_THROWS_WITH_AS(
        run({"particle[0].position=" + vec(0.5, 0.0, -(pipe_radius + 2.0 * r))}, 1e-4),
        doctest::Contains("particle[0].position: centre lies outside the pipe, "
                          "0.003 m beyond its wall"),
        InputError);
  }
  SUBCASE("through: fired at 30 m/s into a very soft wall (G = 1e4 Pa), it passes through") {
    // Hertz max overlap against this wall is ~0.17 m >> r: the centre crosses the wall
    // (an escape in diagnostics), the two-sided wall then pushes it further out, and once
    // it is a radius outside it is removed and counted as escaped.
    // `elbow check` predicts it (elastic overlap > r) and the run is refused without
    // dem.allow_unstable (tests/test_stability.cpp).
    auto sim = run({"particle[0].position=" + vec(0.5, 0.0, -0.02),
                    "particle[0].velocity=" + vec(0.0, 0.0, -30.0),
                    "material.wall.shear_modulus=1e4", "dem.allow_unstable=true"},
                   0.01);
    CHECK(sim->world().get<ParticleState>().size() == 0);
    const auto s = summary_of(*sim);
    CHECK(s["particles"]["escaped"] == 1);
    CHECK(int(s["stability"]["escapes"]) >= 1);
  }
}

TEST_CASE("1 and 2 threads give bitwise-identical particles.h5 on a pipe scene with an inlet") {
  // pipe_inlet.toml for 0.06 s: ~1,400 particles at the end (above the 512-particle grain,
  // so the parallel loops split), wall and pair contacts, outlet and inlet systems, the
  // default reordering every 2000 steps.
  const std::string dir = test::temp_dir("pipe_threads");
  for (int threads : {1, 2}) {
    const auto r = test::run_elbow(fmt::format("run '{}' --quiet --threads {} --out '{}/t{}'",
                                               test::source_path("tests/scenes/pipe_inlet.toml"),
                                               threads, dir, threads));
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  }
  const std::string a = test::read_file(dir + "/t1/particles.h5");
  const std::string b = test::read_file(dir + "/t2/particles.h5");
  REQUIRE(a.size() > 100000);
  CHECK(a == b);
  const auto s1 = nlohmann::json::parse(test::read_file(dir + "/t1/summary.json"));
  const auto s2 = nlohmann::json::parse(test::read_file(dir + "/t2/summary.json"));
  CHECK(int(s1["particles"]["final"]) > 2 * 512);
  CHECK(s1["particles"] == s2["particles"]);
  CHECK(s1["stability"] == s2["stability"]);
}

TEST_CASE("reordering particle storage does not change results") {
  // The same scene with reordering every step and never. Forces are gathered by partner
  // id and outputs are written by id, so the files must be byte-identical except for the
  // one byte of the recorded setting ("dem.reorder_interval = 1" / "= 0" in the
  // elbow_config attribute; HDF5 object times are off, so nothing else differs).
  const std::string dir = test::temp_dir("pipe_reorder");
  for (int interval : {0, 1}) {
    const auto r = test::run_elbow(fmt::format(
        "run '{}' --quiet --set scene.duration=0.02 --set dem.reorder_interval={} --out '{}/r{}'",
        test::source_path("tests/scenes/pipe_inlet.toml"), interval, dir, interval));
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  }
  std::string never = test::read_file(dir + "/r0/particles.h5");
  std::string always = test::read_file(dir + "/r1/particles.h5");
  REQUIRE(never.size() > 50000);
  REQUIRE(patch_setting(always, "dem.reorder_interval = ", '1', '0'));
  CHECK(never == always);

  // And the reordering does happen: storage slots stop being in id order.
  Simulation sim(test::scene("tests/scenes/pipe_inlet.toml", {"dem.reorder_interval=1"}));
  REQUIRE(sim.advance(2000));
  const auto& id = sim.world().get<ParticleProperties>().id;
  REQUIRE(id.size() > 100);
  CHECK_FALSE(std::is_sorted(id.begin(), id.end()));
}

TEST_CASE("probe_sample bins a particle crossing the plane by its place across the pipe") {
  // A hand-made probe at x = 1 m, normal +x, radial (inner -> outer wall) +z, binormal
  // axis x radial = -y, D = 0.05 m, 10 bins and a 5 x 5 map, dt = 1 ms, window (0, 1] s.
  // A particle counts when its position one drift earlier (x - dt v) was upstream and it
  // is now at or past the plane, inside the pipe disk; its bin is floor(10 (u/D + 1/2))
  // with u its radial coordinate. Masses are distinct so each bin's content is traceable.
  ParticleState state;
  ParticleProperties props;
  auto add = [&](std::uint64_t id, Vec3 x, Vec3 v, double radius) {
    append_particle(state, props, id, x, v, Vec3::Zero(), radius, 1000.0, 0);
  };
  add(0, {1.002, 0.0, 0.012}, {3.0, 0.0, 4.0}, 0.001);     // crosses; u = 12 mm: xi 0.74, bin 7
  add(1, {0.999, 0.0, 0.0}, {3.0, 0.0, 0.0}, 0.0011);      // still upstream
  add(2, {1.010, 0.0, 0.0}, {3.0, 0.0, 0.0}, 0.0012);      // was downstream already
  add(3, {0.999, 0.0, 0.0}, {-3.0, 0.0, 0.0}, 0.0013);     // crossed backwards
  add(4, {1.001, 0.0, 0.030}, {3.0, 0.0, 0.0}, 0.0014);    // outside the pipe disk
  add(5, {1.001, 0.005, -0.024}, {2.0, 0.0, 0.0}, 0.0015); // crosses; xi 0.02 (bin 0), w = -5 mm
  add(6, {1.000, 0.0, 0.0}, {1.0, 0.0, 0.0}, 0.0016);      // exactly on the plane: counts; bin 5
  DemSettings settings;
  settings.dt = 1e-3;
  DemClock clock;
  clock.time = 0.5;
  ProbeSet probes;
  probes.diameter = 0.05;
  Probe p;
  p.name = "test";
  p.point = {1.0, 0.0, 0.0};
  p.axis = {1.0, 0.0, 0.0};
  p.radial = {0.0, 0.0, 1.0};
  p.binormal = p.axis.cross(p.radial);
  p.t_start = 0.0;
  p.t_end = 1.0;
  p.bins = 10;
  p.map_bins = 5;
  p.mass.assign(10, 0.0);
  p.speed_mass.assign(10, 0.0);
  p.axial_mass.assign(10, 0.0);
  p.map_mass.assign(25, 0.0);
  probes.probes.push_back(p);
  REQUIRE(probes.probes[0].binormal.isApprox(Vec3(0.0, -1.0, 0.0)));

  probe_sample(state, props, settings, clock, probes);
  const Probe& q = probes.probes[0];
  const auto& m = props.mass;
  CHECK(q.crossings == 3);
  // Particle 3 went upstream through the plane: the backflow, counted apart, never binned.
  CHECK(q.back_crossings == 1);
  CHECK(q.back_mass == m[3]);
  for (int b = 0; b < 10; ++b) {
    CAPTURE(b);
    const double expect = b == 7 ? m[0] : b == 0 ? m[5] : b == 5 ? m[6] : 0.0;
    CHECK(q.mass[std::size_t(b)] == expect);
  }
  CHECK(q.speed_mass[7] == doctest::Approx(m[0] * 5.0).epsilon(1e-14));
  CHECK(q.axial_mass[7] == doctest::Approx(m[0] * 3.0).epsilon(1e-14));
  CHECK(q.speed_mass[0] == doctest::Approx(m[5] * 2.0).epsilon(1e-14));
  // Map rows: radial bin floor(5 xi); columns: binormal w = d . (0, -1, 0), eta = w/D + 1/2.
  // Particle 0: row 3, w = 0 -> column 2. Particle 5: row 0, w = -5 mm, eta 0.4 -> column 2.
  // Particle 6: row 2, column 2.
  for (std::size_t k = 0; k < 25; ++k) {
    CAPTURE(k);
    const double expect = k == 3 * 5 + 2   ? m[0]
                          : k == 0 * 5 + 2 ? m[5]
                          : k == 2 * 5 + 2 ? m[6]
                                           : 0.0;
    CHECK(q.map_mass[k] == expect);
  }
  // Outside the time window nothing is recorded.
  clock.time = 1.5;
  probe_sample(state, props, settings, clock, probes);
  CHECK(probes.probes[0].crossings == 3);

  // And the engine places the paper's H-V stations on the vertical outlet leg, binned from
  // the inner wall (x = 0.5 m side) to the outer wall (+x): bend from (0.5, 0, 0) turning
  // up about the centre (0.5, 0, 0.05), exit at (0.55, 0, 0.05); y/D = 3 is 0.15 m above.
  Simulation sim(test::scene("scenes/hv_bend_dry.toml"));
  const auto& station = sim.world().get<ProbeSet>().probes.at(0);
  CHECK(station.station == 3.0);
  CHECK((station.point - Vec3(0.55, 0.0, 0.2)).norm() < 1e-12);
  CHECK((station.axis - Vec3(0.0, 0.0, 1.0)).norm() < 1e-12);
  CHECK((station.radial - Vec3(1.0, 0.0, 0.0)).norm() < 1e-12);
}
