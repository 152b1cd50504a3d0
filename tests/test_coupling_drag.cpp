// SPDX-License-Identifier: MIT
// Gas-particle force laws (systems/coupling/drag.hpp) against independent numbers: the
// drag coefficients by hand, the terminal velocity of a falling sphere found by bisection
// on the closed-form law and reached by integrating the particle ODE with the library's
// drag function, and the start-up of a particle at rest in a uniform stream; fluid_force's
// block loops against the scalar laws, bit for bit.
#include "systems/coupling/coupling_systems.hpp"
#include "systems/coupling/drag.hpp"
#include <cmath>
#include <cstring>
#include <doctest/doctest.h>
#include <functional>
#include <vector>

using namespace elbow;

namespace {

constexpr double g = 9.81, rho_p = 1123.0;
const GasProperties air{1.225, 1.8e-5};

double mass(double d) {
  return rho_p * M_PI * d * d * d / 6.0;
}

// The drag force magnitude written from docs/coupling.md directly, as C_D (not C_D Re):
// 1/2 C_D rho_g (pi d^2 / 4) w^2, Re = eps rho_g d w / mu_g.
double schiller_naumann_closed_form(double d, double eps, double w) {
  const double re = eps * air.density * d * w / air.viscosity;
  const double cd = re <= 0.5    ? 24.0 / re
                    : re <= 1000 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687))
                                 : 0.44;
  return 0.5 * cd * air.density * M_PI * d * d / 4.0 * w * w;
}

// Di Felice at eps = 1 (voidage function 1): C_D = (0.63 + 4.8 / sqrt(Re))^2.
double di_felice_closed_form_eps1(double d, double w) {
  const double re = air.density * d * w / air.viscosity;
  const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  return 0.5 * cd * air.density * M_PI * d * d / 4.0 * w * w;
}

// v with m g = drag(v), by bisection on [0, 100] m/s (drag grows with v).
double terminal_by_bisection(const std::function<double(double)>& drag, double m) {
  double lo = 0.0, hi = 100.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (drag(mid) < m * g ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// dv/dt = g - f(v)/m for a particle falling (v downward, positive) through still air, with
// the library's drag_force (slip u - v = -v), RK4.
double fall(DragLaw law, double d, double t_end, double dt) {
  const double m = mass(d);
  auto accel = [&](double v) {
    const Vec3 f = drag_force(law, air, d, 1.0, Vec3(0, 0, v)); // gas at rest, particle at -v
    return g - f.z() / m;
  };
  double v = 0.0;
  for (double t = 0; t < t_end; t += dt) {
    const double k1 = accel(v), k2 = accel(v + 0.5 * dt * k1), k3 = accel(v + 0.5 * dt * k2),
                 k4 = accel(v + dt * k3);
    v += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return v;
}

} // namespace

TEST_CASE("Schiller-Naumann drag coefficient in its three ranges, by hand") {
  // C_D = (C_D Re) / Re. Hand values: 24/0.3 = 80; 24/100 (1 + 0.15 * 100^0.687) with
  // 100^0.687 = 23.6592 -> 1.09173; 0.44 above Re = 1000.
  CHECK(schiller_naumann_cd_re(0.3) / 0.3 == doctest::Approx(80.0).epsilon(1e-14));
  CHECK(schiller_naumann_cd_re(100.0) / 100.0 == doctest::Approx(1.091732).epsilon(1e-6));
  CHECK(schiller_naumann_cd_re(2000.0) / 2000.0 == doctest::Approx(0.44).epsilon(1e-14));
  // Re uses eps_g: at eps = 0.5 the same slip has half the Reynolds number.
  const double d = 3e-3, w = 2.0;
  const double re1 = particle_reynolds(air, d, 1.0, w);
  CHECK(re1 == doctest::Approx(1.225 * 3e-3 * 2.0 / 1.8e-5).epsilon(1e-14));
  CHECK(particle_reynolds(air, d, 0.5, w) == doctest::Approx(0.5 * re1).epsilon(1e-14));
  CHECK(drag_coefficient(DragLaw::schiller_naumann, air, d, 0.5, w) * w ==
        doctest::Approx(schiller_naumann_closed_form(d, 0.5, w)).epsilon(1e-12));
  // Zero slip: finite coefficient (Stokes 3 pi mu d / eps), zero force.
  CHECK(drag_coefficient(DragLaw::schiller_naumann, air, d, 1.0, 0.0) ==
        doctest::Approx(3.0 * M_PI * air.viscosity * d).epsilon(1e-14));
  CHECK(drag_force(DragLaw::schiller_naumann, air, d, 1.0, Vec3::Zero()) == Vec3::Zero());
}

TEST_CASE("Schiller-Naumann over a block is bitwise drag_coefficient, in every range") {
  // fluid_force takes the block form (vectorised but for the pow); the particles' forces stay
  // byte-identical only if each coefficient is. Slip speeds from rest to Re ~ 5e4 (all three
  // ranges and their edges), mixed sizes and gas fractions, a NaN slip passed through.
  std::vector<double> d, eps, w;
  for (int i = 0; i < 3000; ++i) {
    d.push_back(1e-4 + 4e-3 * std::fmod(0.618034 * i, 1.0));
    eps.push_back(i % 2 ? 1.0 : 0.4 + 0.6 * std::fmod(0.414214 * i, 1.0));
    w.push_back(i % 97 == 0 ? 0.0 : 200.0 * std::pow(std::fmod(0.732051 * i, 1.0), 3.0));
  }
  for (double re_edge : {0.5, 1000.0}) { // exactly on each range's edge
    d.push_back(1e-3), eps.push_back(1.0);
    w.push_back(re_edge * air.viscosity / (air.density * 1e-3));
  }
  d.push_back(1e-3), eps.push_back(1.0), w.push_back(std::nan(""));
  std::vector<double> beta(d.size());
  schiller_naumann_coefficients(air, d.size(), d.data(), eps.data(), w.data(), beta.data());
  int low = 0, mid = 0, high = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double want = drag_coefficient(DragLaw::schiller_naumann, air, d[i], eps[i], w[i]);
    const double re = particle_reynolds(air, d[i], eps[i], w[i]);
    (re <= 0.5 ? low : re <= 1000 ? mid : high) += 1;
    CHECK_MESSAGE((std::memcmp(&want, &beta[i], sizeof want) == 0), "d ", d[i], " eps ", eps[i],
                  " w ", w[i], ": ", want, " against ", beta[i]);
  }
  CHECK(low > 30);
  CHECK(mid > 1000);
  CHECK(high > 100);
}

TEST_CASE("Di Felice drag: Dallavalle C_D and the voidage function eps^(2 - chi)") {
  // chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2): at Re = 10^1.5 the exponent is 3.05.
  const double re = std::pow(10.0, 1.5);
  CHECK(di_felice_chi(re) == doctest::Approx(3.05).epsilon(1e-14));
  const double d = 3e-3, w = re * air.viscosity / (air.density * d); // Re at eps = 1
  const double beta1 = drag_coefficient(DragLaw::di_felice, air, d, 1.0, w);
  CHECK(beta1 * w == doctest::Approx(di_felice_closed_form_eps1(d, w)).epsilon(1e-12));
  // At eps = 0.6, by hand: Re' = 0.6 Re, C_D (Re') from Dallavalle, times 0.6^(2 - chi(Re')).
  const double rp = 0.6 * re, cd = std::pow(0.63 + 4.8 / std::sqrt(rp), 2);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * std::pow(1.5 - std::log10(rp), 2));
  const double f = 0.5 * cd * air.density * M_PI * d * d / 4.0 * w * w * std::pow(0.6, 2.0 - chi);
  CHECK(drag_coefficient(DragLaw::di_felice, air, d, 0.6, w) * w ==
        doctest::Approx(f).epsilon(1e-12));
}

TEST_CASE("a 3 mm, 1123 kg/m^3 sphere falling through still air reaches the drag law's terminal "
          "velocity") {
  // Terminal velocity from m g = drag(v) by bisection on the closed-form law (~9 m/s,
  // Re ~ 1800: the 0.44 plateau), and reached by integrating dv/dt = g - f(v)/m with the
  // library's drag function for 10 s (~11 relaxation times v_t / g: tanh(11) = 1 - 5e-10).
  // The issue asks for 1 %; both sides are exact to ~1e-9, so 1e-6 is checked. A 0.5 mm
  // sphere (Re ~ 120, the intermediate range) and the Di Felice law at eps = 1 likewise.
  struct Case {
    DragLaw law;
    double d;
    std::function<double(double)> closed_form;
  };
  const Case cases[] = {
      {DragLaw::schiller_naumann, 3e-3,
       [](double v) { return schiller_naumann_closed_form(3e-3, 1.0, v); }},
      {DragLaw::schiller_naumann, 0.5e-3,
       [](double v) { return schiller_naumann_closed_form(0.5e-3, 1.0, v); }},
      {DragLaw::di_felice, 3e-3, [](double v) { return di_felice_closed_form_eps1(3e-3, v); }},
  };
  for (const Case& c : cases) {
    const double v_t = terminal_by_bisection(c.closed_form, mass(c.d));
    const double v = fall(c.law, c.d, 10.0, 1e-3);
    CHECK(v == doctest::Approx(v_t).epsilon(1e-6));
  }
  const double v3 = terminal_by_bisection(cases[0].closed_form, mass(3e-3));
  CHECK(v3 ==
        doctest::Approx(std::sqrt(4.0 * g * 3e-3 * rho_p / (3.0 * 0.44 * 1.225))).epsilon(1e-9));
  CHECK(particle_reynolds(air, 3e-3, 1.0, v3) > 1000.0); // on the plateau, as stated
  CHECK(particle_reynolds(air, 0.5e-3, 1.0,
                          terminal_by_bisection(cases[1].closed_form, mass(0.5e-3))) < 1000.0);
}

TEST_CASE("a particle at rest in a uniform stream accelerates as the drag law predicts") {
  // Initial acceleration a0 = drag(U) / m from the closed form; the velocity after 50 ms
  // against an RK4 integration of dv/dt = drag(U - v)/m with the closed-form law at a
  // 1e-6 s step, while the library's drag_force is stepped like the DEM (symplectic
  // Euler at 5e-6 s, first order: ~5e-6 relative over 50 ms, checked at 1e-4).
  const double d = 2.8e-3, U = 11.9, m = mass(d);
  const Vec3 stream(U, 0, 0);
  for (double eps : {1.0, 0.7}) {
    const Vec3 f0 = drag_force(DragLaw::schiller_naumann, air, d, eps, stream);
    CHECK(f0.x() / m ==
          doctest::Approx(schiller_naumann_closed_form(d, eps, U) / m).epsilon(1e-12));
    CHECK(f0.y() == 0.0);
    double v_ref = 0.0;
    const double h = 1e-6;
    for (int k = 0; k < 50000; ++k) {
      auto a = [&](double v) { return schiller_naumann_closed_form(d, eps, U - v) / m; };
      const double k1 = a(v_ref), k2 = a(v_ref + 0.5 * h * k1), k3 = a(v_ref + 0.5 * h * k2),
                   k4 = a(v_ref + h * k3);
      v_ref += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    Vec3 v = Vec3::Zero();
    for (int k = 0; k < 10000; ++k)
      v += 5e-6 / m * drag_force(DragLaw::schiller_naumann, air, d, eps, stream - v);
    CHECK(v.x() == doctest::Approx(v_ref).epsilon(1e-4));
    CHECK(v_ref > 0.1 * f0.x() / m * 0.05); // it did accelerate (a sizeable part of a0 t)
  }
}

TEST_CASE("pressure-gradient force is -V_p grad p") {
  // Hydrostatic air, grad p = rho_g g (downward g): f_B = rho_g V_p g upward (buoyancy).
  const double r = 1.5e-3, volume = 4.0 / 3.0 * M_PI * r * r * r;
  const Vec3 f = pressure_gradient_force(r, Vec3(0, 0, -1.225 * 9.81));
  CHECK(f.z() == doctest::Approx(1.225 * 9.81 * volume).epsilon(1e-14));
  CHECK(f.x() == 0.0);
}

TEST_CASE("model A bookkeeping: the particle feels drag + f_B, S gets drag (traditional) or both "
          "(simplified)") {
  // docs/coupling.md: in the traditional model the gas already has -eps_g grad p, so depositing f_B
  // too would count the pressure force on the particles twice.
  const Vec3 drag(3e-5, -1e-6, 2e-6), f_b(0, 0, 1.7e-7);
  const GasForceSplit t = split_gas_force(GasModel::traditional, drag, f_b);
  const GasForceSplit s = split_gas_force(GasModel::simplified, drag, f_b);
  CHECK(t.on_particle == drag + f_b);
  CHECK(s.on_particle == drag + f_b);
  CHECK(t.deposited == drag);
  CHECK(s.deposited == drag + f_b);
}

TEST_CASE("fluid_force gives each particle drag_force and split_gas_force's values bit for bit") {
  // fluid_force runs its loops per column over blocks of 256 (systems/coupling/
  // coupling_systems.cpp); this checks it against the scalar laws particle by particle, for
  // both laws and both models, over 700 particles (a partial last block) with slips in every
  // Schiller-Naumann range and pending sums already under way.
  for (const DragLaw law : {DragLaw::schiller_naumann, DragLaw::di_felice})
    for (const GasModel model : {GasModel::simplified, GasModel::traditional}) {
      CouplingSettings settings;
      settings.drag_law = law;
      settings.model = model;
      settings.gas = air;
      DemSettings dem;
      dem.parallel.serial_below = 0; // the parallel path, in ranges of 64
      dem.parallel.grain = 64;
      const std::size_t n = 700;
      ParticleState state;
      ParticleProperties props;
      ParticleGasState gs;
      std::uint64_t seed = 12345;
      auto uniform = [&seed](double lo, double hi) { // a small LCG: any spread will do
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        return lo + (hi - lo) * double(seed >> 11) * 0x1.0p-53;
      };
      auto vec = [&](double s) { return Vec3(uniform(-s, s), uniform(-s, s), uniform(-s, s)); };
      for (std::size_t p = 0; p < n; ++p) {
        append_particle(state, props, p, vec(0.5), vec(8.0), vec(50.0), uniform(1e-4, 3e-3), rho_p,
                        0);
        // slip speeds from ~1e-4 to ~20 m/s: Re from below 0.5 to above 1000
        const double scale = std::pow(10.0, uniform(-4.0, 1.3));
        gs.gas_velocity.push_back(state.velocity.get(p) + vec(scale));
        gs.pressure_force.push_back(vec(1e-6));
        gs.eps_g.push_back(model == GasModel::traditional ? uniform(0.4, 1.0) : 1.0);
        gs.pending_force.push_back(vec(1e-4));
        gs.pending_beta.push_back(uniform(0.0, 1e-4));
        gs.pending_position.push_back(vec(3.0));
        gs.pending_steps.push_back(double(p % 7));
        gs.evaluated.push_back(1);
      }
      const ParticleGasState before = gs;
      FluidForces fluid;
      CouplingAccumulator acc;
      fluid_force(settings, dem, state, props, gs, fluid, acc);
      Vec3 felt = Vec3::Zero(), felt_drag = Vec3::Zero();
      for (std::size_t p = 0; p < n; ++p) {
        const Vec3 slip = before.gas_velocity.get(p) - state.velocity.get(p);
        const double beta =
            drag_coefficient(law, air, 2.0 * props.radius[p], before.eps_g[p], slip.norm());
        const GasForceSplit f = split_gas_force(
            model, drag_force(law, air, 2.0 * props.radius[p], before.eps_g[p], slip),
            before.pressure_force.get(p));
        REQUIRE(fluid.force.get(p) == f.on_particle);
        REQUIRE(gs.pending_force.get(p) == before.pending_force.get(p) + f.deposited);
        REQUIRE(gs.pending_beta[p] == before.pending_beta[p] + beta);
        REQUIRE(gs.pending_position.get(p) ==
                before.pending_position.get(p) + state.position.get(p));
        REQUIRE(gs.pending_steps[p] == before.pending_steps[p] + 1.0);
        felt += f.on_particle;
        felt_drag += f.on_particle - before.pressure_force.get(p);
      }
      CHECK(acc.felt == felt);
      CHECK(acc.felt_drag == felt_drag);
    }
}
