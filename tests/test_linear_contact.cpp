// SPDX-License-Identifier: MIT
// The second contact law, `dem.contact_model = "linear_spring_dashpot"`
// (systems/linear_spring_dashpot.hpp), against the damped linear oscillator it is: the
// restitution e exactly, the contact time pi / omega_d and the peak overlap of the closed
// form, on a wall impact (the wall contacts' scalar path) and a head-on pair (the pair
// block); its elastic peak overlap equals Hertz's at the stiffness speed, which is how its
// stiffness is defined; and `elbow check` and the time-step study use it.
#include "engine/run/simulation.hpp"
#include "engine/scene/timestep_check.hpp"
#include "systems/linear_spring_dashpot.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <numbers>

using namespace elbow;

namespace {

constexpr double radius = 0.002, density = 1123.0;
const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;

// The wall-impact scene's pair constants (particle on wall, both G = 1e7 Pa, nu = 0.3).
PairConstants wall_pair(double e, double speed) {
  Material m;
  m.shear_modulus = 1e7;
  m.poisson = 0.3;
  m.restitution = e;
  PairConstants pc = mix_materials(m, m);
  pc.model = ContactModel::linear_spring_dashpot;
  pc.characteristic_speed = speed;
  return pc;
}

Collision wall_impact(double e, double v, double dt) {
  const double t_c = linear_law::collision_time(wall_pair(e, v), mass, radius);
  const double duration = 1e-4 / v + 2 * t_c;
  Simulation sim(test::scene("scenes/wall_impact.toml",
                             {"dem.contact_model=\"linear_spring_dashpot\"",
                              fmt::format("material.particle.restitution={:.17g}", e),
                              fmt::format("material.wall.restitution={:.17g}", e),
                              fmt::format("particle[0].velocity=[0.0, 0.0, {:.17g}]", -v),
                              fmt::format("dem.dt={:.17g}", dt),
                              fmt::format("scene.duration={:.17g}", duration)}));
  REQUIRE(sim.advance(std::uint64_t(std::ceil(duration / dt))));
  const auto& collisions = sim.world().get<ImpactMonitor>().collisions;
  REQUIRE(collisions.size() == 1);
  return collisions.front();
}

} // namespace

TEST_CASE("linear law, wall impact: restitution, contact time and peak overlap of the damped "
          "oscillator") {
  // dt = 0.01 sqrt(m/k_n): ~300 steps per contact. The velocity-Verlet error in e and t_c is
  // O(dt^2) ~ 1e-4 relative; the tolerances (2e-3 for e and the overlap, one step plus 0.2 %
  // for t_c) leave room for it and fail on a dashpot off by 2 % or a stiffness off by 1 %.
  for (const double e : {0.4, 0.9})
    for (const double v : {1.0, 7.0}) {
      CAPTURE(e);
      CAPTURE(v);
      const PairConstants pc = wall_pair(e, v);
      const double k = linear_law::normal_stiffness(pc, mass, radius);
      const double dt = 0.01 * std::sqrt(mass / k);
      const Collision c = wall_impact(e, v, dt);
      CHECK(c.speed_out / c.speed_in == doctest::Approx(e).epsilon(2e-3));
      const double t_c = linear_law::collision_time(pc, mass, radius);
      CHECK(std::abs((c.t_end - c.t_begin) - t_c) < dt + 2e-3 * t_c);
      CHECK(c.max_overlap ==
            doctest::Approx(linear_law::max_overlap(pc, mass, radius, v)).epsilon(2e-3));
    }
}

TEST_CASE("linear law: its elastic peak overlap is Hertz's at the stiffness speed") {
  // k_n = (16/15) E* sqrt(R*) (15 m* V^2 / (16 E* sqrt(R*)))^(1/5) gives V sqrt(m*/k_n) =
  // (15 m* V^2 / (16 E* sqrt(R*)))^(2/5), Hertz's elastic peak: equal to round-off.
  for (const double v : {0.5, 3.0, 20.0}) {
    PairConstants pc = wall_pair(1.0, v);
    CHECK(linear_law::max_overlap(pc, mass, radius, v) ==
          doctest::Approx(hertz_max_overlap(mass, radius, pc.effective_youngs, v)).epsilon(1e-12));
  }
}

TEST_CASE("linear law, head-on pair: the pair block gives e and the contact time") {
  // Two equal spheres (m* = m/2, R* = R/2) closing at 4 m/s; the stiffness speed is the
  // scene's impact speed, the largest initial particle speed (3 m/s).
  Simulation sim(test::scene("tests/scenes/two_spheres.toml",
                             {"dem.contact_model=\"linear_spring_dashpot\"",
                              "particle[1].position=[0.0021, 0.0, 0.0]",
                              "particle[0].angular_velocity=[0.0, 0.0, 0.0]"}));
  const auto& st = sim.world().get<ParticleState>();
  const PairConstants& pc = sim.world().get<MaterialTable>().pair(0, 0);
  REQUIRE(pc.model == ContactModel::linear_spring_dashpot);
  CHECK(pc.characteristic_speed == 3.0);
  const double m = sim.world().get<ParticleProperties>().mass[0];
  const double t_c = linear_law::collision_time(pc, 0.5 * m, 0.5 * radius);
  const double dt = sim.world().get<DemSettings>().dt;
  REQUIRE(t_c / dt > 100);
  const double before = st.velocity.x[0] - st.velocity.x[1];
  std::size_t touching = 0;
  double peak = 0;
  for (int k = 0; k < 4000; ++k) {
    REQUIRE(sim.advance(1));
    for (double overlap : sim.world().get<NeighbourList>().overlap)
      if (overlap > 0) {
        ++touching;
        peak = std::max(peak, overlap);
      }
  }
  const double after = st.velocity.x[1] - st.velocity.x[0];
  CHECK(after / before == doctest::Approx(0.4).epsilon(2e-3));
  // Each pair is two entries of the neighbour list, both touching on the same steps.
  CHECK(std::abs(double(touching / 2) * dt - t_c) < 2 * dt);
  CHECK(peak ==
        doctest::Approx(linear_law::max_overlap(pc, 0.5 * m, 0.5 * radius, before)).epsilon(2e-3));
}

TEST_CASE("linear law: elbow check and the time-step study use its stiffness") {
  const std::string dir = test::temp_dir("linear_study");
  const std::string scene = dir + "/energy_linear.toml";
  std::ofstream(scene) << test::read_file(test::source_path("scenes/energy_test.toml")) << "\n";
  // the key into the scene's [dem] table
  std::string text = test::read_file(scene);
  const auto at = text.find("[dem]");
  REQUIRE(at != std::string::npos);
  text.insert(at + 5, "\ncontact_model = \"linear_spring_dashpot\"");
  std::ofstream(scene) << text;
  const auto check = test::run_elbow(fmt::format("check '{}'", scene));
  REQUIRE_MESSAGE(check.exit_code == 0, check.output);
  const auto hertz =
      test::run_elbow(fmt::format("check '{}'", test::source_path("scenes/energy_test.toml")));
  CHECK(check.output.find("k_n (linear, at the impact speed)") != std::string::npos);
  CHECK(check.output.find("collision time (damped, exact)") != std::string::npos);
  CHECK(hertz.output.find("k_n = (4/3) E* sqrt(R*)") != std::string::npos);
  const auto study = test::run_elbow(
      fmt::format("study timestep --scene '{}' --shear-modulus 1e7 --fraction 0.1 0.4 "
                  "--collisions 50 --out '{}/out'",
                  scene, dir));
  REQUIRE_MESSAGE(study.exit_code == 0, study.output);
  CHECK(std::ifstream(dir + "/out/timestep.csv").good());
  // The overlap study on the wall impact with the linear law: at each case's own speed
  // (its stiffness speed) the damped peak overlap of the closed form, to the study's own
  // step: dt = 0.02 sqrt(m/k_n), ~160 steps per contact, where the velocity-dependent
  // dashpot costs the integrator 0.8 % of the peak (measured; 0.02 % at dt = 1e-7 s), so
  // 1.5 %. The check reports the linear law's stiffness and exact scales.
  const std::string impact = dir + "/impact_linear.toml";
  text = test::read_file(test::source_path("scenes/wall_impact.toml"));
  text.insert(text.find("[dem]") + 5, "\ncontact_model = \"linear_spring_dashpot\"");
  std::ofstream(impact) << text;
  const auto overlap = test::run_elbow(fmt::format(
      "study overlap --scene '{}' --shear-modulus 1e7 --speed 4 --out '{}/ov'", impact, dir));
  REQUIRE_MESSAGE(overlap.exit_code == 0, overlap.output);
  const std::string csv = test::read_file(dir + "/ov/overlap.csv");
  const auto row = csv.find("\n1e+07,4,");
  REQUIRE_MESSAGE(row != std::string::npos, csv);
  const double percent = std::stod(csv.substr(row + 9));
  const double expected =
      100.0 * linear_law::max_overlap(wall_pair(0.4, 4.0), mass, radius, 4.0) / (2 * radius);
  CHECK(percent == doctest::Approx(expected).epsilon(1.5e-2));
}
