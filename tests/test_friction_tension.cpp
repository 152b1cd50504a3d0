// SPDX-License-Identifier: MIT
// Friction and rolling resistance act on max(F_n, 0), not |F_n| (docs/dem.md): the damped
// Hertz contact ends in tension, which presses nothing together. Oblique and spinning
// impacts at e = 0.4 against an independent result: the normal motion is integrated by
// RK4 at a fine step (a 1-D ODE, independent of the engine's integrator and kernels), and
// in a contact that slides throughout the tangential impulse is mu times the compressive
// normal impulse, the rolling torque mu_r R times it. The |F_n| law would add the tensile
// impulse (~5 % here): each test checks that the engine is far from that too.
#include "engine/run/simulation.hpp"
#include "systems/hertz_mindlin.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>

using namespace elbow;

namespace {

constexpr double radius = 0.002, density = 1123.0;

// Impulses of the normal force over one contact, from the approach speed v_n.
struct NormalImpulse {
  double compressive = 0;    // integral of max(F_n, 0) dt, N s
  double tensile = 0;        // integral of max(-F_n, 0) dt
  double overlap_moment = 0; // integral of delta max(F_n, 0) dt (lever R - delta), N m s
  double exit_speed = 0;     // separation speed at the end, m/s
};

// delta'' = -F_n / m*, F_n = (4/3) E* sqrt(R*) delta^1.5 - 2 sqrt(5/6) beta sqrt(S_n m*) delta'
// (docs/dem.md, the relative normal velocity is -delta'), RK4 from first touch to separation.
NormalImpulse normal_impulse(const PairConstants& c, double r_eff, double m_eff, double v_n) {
  const double k = 4.0 / 3.0 * c.effective_youngs * std::sqrt(r_eff);
  auto force = [&](double d, double dd) {
    d = std::max(d, 0.0);
    const double sn = 2.0 * c.effective_youngs * std::sqrt(r_eff * d);
    return k * d * std::sqrt(d) - damping_factor * c.beta * std::sqrt(sn * m_eff) * dd;
  };
  // state: delta, delta', P+, P-, Q+
  using S = std::array<double, 5>;
  auto rhs = [&](const S& s) {
    const double f = force(s[0], s[1]);
    return S{s[1], -f / m_eff, std::max(f, 0.0), std::max(-f, 0.0), s[0] * std::max(f, 0.0)};
  };
  // Hertz contact time scale (m*^2 / (R* E*^2 v))^(1/5); 4e5 steps of it.
  const double t_c =
      std::pow(m_eff * m_eff / (r_eff * c.effective_youngs * c.effective_youngs * v_n), 0.2);
  const double h = t_c / 4e5;
  S s{0.0, v_n, 0, 0, 0};
  for (int step = 0; step < 10000000 && !(s[0] < 0.0 && s[1] < 0.0); ++step) {
    const S k1 = rhs(s);
    S t;
    for (int i = 0; i < 5; ++i)
      t[i] = s[i] + 0.5 * h * k1[i];
    const S k2 = rhs(t);
    for (int i = 0; i < 5; ++i)
      t[i] = s[i] + 0.5 * h * k2[i];
    const S k3 = rhs(t);
    for (int i = 0; i < 5; ++i)
      t[i] = s[i] + h * k3[i];
    const S k4 = rhs(t);
    for (int i = 0; i < 5; ++i)
      s[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return {s[2], s[3], s[4], -s[1]};
}

double sphere_mass() {
  return density * 4.0 / 3.0 * M_PI * radius * radius * radius;
}
double sphere_inertia() {
  return 0.4 * sphere_mass() * radius * radius;
}

// A sphere hitting the floor at normal speed v_n, tangential speed v_t, spin w_z about the
// normal, no gravity; returns the simulation after the contact is over.
Simulation wall_impact(double v_n, double v_t, double w_z, double mu, double mu_r, double dt) {
  return Simulation(
      test::scene("tests/scenes/sliding.toml",
                  {"scene.gravity=[0.0, 0.0, 0.0]",
                   fmt::format("particle[0].position=[0.0, 0.0, {:.17g}]", radius + 1e-7),
                   fmt::format("particle[0].velocity=[{:.17g}, 0.0, {:.17g}]", v_t, -v_n),
                   fmt::format("particle[0].angular_velocity=[0.0, 0.0, {:.17g}]", w_z),
                   fmt::format("material.particle.friction={:.17g}", mu),
                   fmt::format("material.wall.friction={:.17g}", mu),
                   fmt::format("material.particle.rolling_friction={:.17g}", mu_r),
                   fmt::format("material.wall.rolling_friction={:.17g}", mu_r),
                   fmt::format("dem.dt={:.17g}", dt), "material.particle.density=1123",
                   "material.wall.density=1123"}));
}

// Two equal spheres meeting along x at relative normal speed v_n, relative tangential speed
// v_t (along y) and spins +-w_x about the line of centres.
Simulation pair_impact(double v_n, double v_t, double w_x, double mu, double mu_r, double dt) {
  const double half_gap = radius + 5e-8;
  return Simulation(test::scene(
      "tests/scenes/two_spheres.toml",
      {fmt::format("particle[0].position=[{:.17g}, 0.0, 0.0]", -half_gap),
       fmt::format("particle[1].position=[{:.17g}, 0.0, 0.0]", half_gap),
       fmt::format("particle[0].velocity=[{:.17g}, {:.17g}, 0.0]", 0.5 * v_n, 0.5 * v_t),
       fmt::format("particle[1].velocity=[{:.17g}, {:.17g}, 0.0]", -0.5 * v_n, -0.5 * v_t),
       fmt::format("particle[0].angular_velocity=[{:.17g}, 0.0, 0.0]", w_x),
       fmt::format("particle[1].angular_velocity=[{:.17g}, 0.0, 0.0]", -w_x),
       fmt::format("particle[0].radius={:.17g}", radius),
       fmt::format("particle[1].radius={:.17g}", radius),
       fmt::format("material.particle.friction={:.17g}", mu),
       fmt::format("material.particle.rolling_friction={:.17g}", mu_r),
       fmt::format("dem.dt={:.17g}", dt), "material.particle.density=1123"}));
}

// Runs 1 ms (the contacts last ~0.25 ms) and checks the contact is over.
void run_past_contact(Simulation& sim, double dt) {
  REQUIRE(sim.advance(std::uint64_t(std::llround(1e-3 / dt))));
  for (double overlap : sim.world().get<NeighbourList>().overlap)
    REQUIRE(overlap <= 0.0);
  for (double overlap : sim.world().get<WallContacts>().max_overlap)
    REQUIRE(overlap < 0.0);
}

} // namespace

// Tolerance 0.5 %: the engine's velocity-Verlet sums F dt over ~1,000 steps of a contact
// whose ends are smooth (F ~ sqrt(delta)), against an RK4 reference converged far below
// that; the |F_n| law differs by the tensile impulse, ~5 % of the compressive one here
// (checked: the tests fail with the |F_n| cap, by 4.9 %).
TEST_CASE("sliding wall impact at e = 0.4: friction impulse is mu times the compressive impulse") {
  const double v_n = 1.0, v_t = 3.0, mu = 0.3, dt = 2e-7;
  Simulation sim = wall_impact(v_n, v_t, 0.0, mu, 0.0, dt);
  run_past_contact(sim, dt);
  const auto& mats = sim.world().get<MaterialTable>();
  const PairConstants& c = mats.pair(0, 1);
  const double m = sphere_mass(), inertia = sphere_inertia();
  const NormalImpulse p = normal_impulse(c, radius, m, v_n);
  // Sanity of the reference: the restitution of this damping is e exactly (docs/dem.md).
  CHECK(p.exit_speed == doctest::Approx(0.4 * v_n).epsilon(2e-3));
  REQUIRE(p.tensile > 0.03 * p.compressive); // the contact does end in tension

  const auto& st = sim.world().get<ParticleState>();
  const double dv = v_t - st.velocity.x[0];
  const double dw = st.angular_velocity.y[0]; // friction along -x at the bottom spins it +y
  const double slip = st.velocity.x[0] - st.angular_velocity.y[0] * radius;
  REQUIRE(slip > 0.5); // slid throughout: the friction was at its Coulomb cap
  CHECK(dv == doctest::Approx(mu * p.compressive / m).epsilon(5e-3));
  CHECK(dw ==
        doctest::Approx(mu * (radius * p.compressive - p.overlap_moment) / inertia).epsilon(5e-3));
  CHECK(st.velocity.z[0] == doctest::Approx(p.exit_speed).epsilon(5e-3));
  // What |F_n| would give: distinctly more.
  CHECK(std::abs(dv / (mu * (p.compressive + p.tensile) / m) - 1.0) > 0.03);
}

TEST_CASE("spinning wall impact at e = 0.4: rolling torque acts on the compressive force only") {
  // Spin about the wall normal: the contact point does not slip, only the rolling torque
  // -mu_r max(F_n, 0) R w/|w| acts, so the spin drops by mu_r R P+ / I.
  const double v_n = 1.0, w0 = 200.0, mu_r = 0.05, dt = 2e-7;
  Simulation sim = wall_impact(v_n, 0.0, w0, 0.3, mu_r, dt);
  run_past_contact(sim, dt);
  const PairConstants& c = sim.world().get<MaterialTable>().pair(0, 1);
  const NormalImpulse p = normal_impulse(c, radius, sphere_mass(), v_n);
  const double dw = w0 - sim.world().get<ParticleState>().angular_velocity.z[0];
  CHECK(dw == doctest::Approx(mu_r * radius * p.compressive / sphere_inertia()).epsilon(5e-3));
  CHECK(std::abs(dw / (mu_r * radius * (p.compressive + p.tensile) / sphere_inertia()) - 1.0) >
        0.03);
}

TEST_CASE(
    "spinning pair impact at e = 0.4: the vectorised kernel's rolling torque acts on max(F_n, 0)") {
  // Two equal spheres (m* = m/2, R* = R/2) spinning in opposite senses about the line of
  // centres: no slip at the contact point, so only the rolling torque acts and each spin
  // drops by mu_r R P+ / I. (The kernel's Coulomb cap is checked against the scalar kernel
  // on tensile contacts in test_pair_kernel.cpp; an oblique pair impact is no clean
  // reference, since the relative sliding turns the line of centres during the contact.)
  const double v_n = 1.0, w0 = 200.0, mu_r = 0.05, dt = 2e-7;
  Simulation sim = pair_impact(v_n, 0.0, w0, 0.3, mu_r, dt);
  run_past_contact(sim, dt);
  const PairConstants& c = sim.world().get<MaterialTable>().pair(0, 0);
  const NormalImpulse p = normal_impulse(c, 0.5 * radius, 0.5 * sphere_mass(), v_n);
  REQUIRE(p.tensile > 0.03 * p.compressive);
  const auto& st = sim.world().get<ParticleState>();
  const double dw = w0 - st.angular_velocity.x[0];
  CHECK(dw == doctest::Approx(mu_r * radius * p.compressive / sphere_inertia()).epsilon(5e-3));
  CHECK(st.angular_velocity.x[1] == -st.angular_velocity.x[0]); // mirror images, bit for bit
  CHECK(std::abs(dw / (mu_r * radius * (p.compressive + p.tensile) / sphere_inertia()) - 1.0) >
        0.03);
}
