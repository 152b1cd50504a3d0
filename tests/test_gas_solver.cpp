// SPDX-License-Identifier: MIT
// Gas solver verification (issue 4, "Done when" 1). Each case names its reference. The
// straight-pipe cases use a short periodic pipe (8 cells long): fully developed pipe flow
// does not change along the axis, so the period length does not matter and the test stays
// fast. The bend cases use a shortened H-V bend (0.1 m in, 0.2 m out) with the default
// 5 mm cells, dt = 5e-4 s and 16 m/s, i.e. the same CFL number (1.6) and cut-cell
// geometry as the full case at a fifth of its cost.
#include "engine/core/gas_stage.hpp"
#include "support.hpp"
#include "systems/gas/gas_grid.hpp"
#include "systems/gas/gas_sampling.hpp"
#include <cmath>
#include <cstring>
#include <doctest/doctest.h>
#include <memory>
#include <stdexcept>
#include <tbb/global_control.h>

using namespace elbow;

namespace {

constexpr double kD = 0.05, kR = 0.025;

PipeSystem straight_pipe(double length) {
  return test::straight_pipe(kD, length);
}

PipeSystem short_hv_bend() {
  return build_single_bend_pipe(kD, 0.1, 0.05, 0.2);
}

// Periodic straight pipe along x driven by a uniform body force G (Pa/m) through the
// momentum-source field S (the equations carry -S, so S = -G x).
std::unique_ptr<GasRig> make_periodic(const GasSolverSettings& s, bool centred, double G,
                                      double length = 0.04) {
  FluidGridOptions o;
  o.periodic = true;
  o.axis_through_cell_centres = centred;
  auto P = std::make_unique<GasRig>(straight_pipe(length), s, o);
  std::fill(P->source().S.x.begin(), P->source().S.x.end(), -G);
  return P;
}

double bulk_velocity(const GasRig& P) {
  return gas_plane_flux(P.grid(), P.velocity(), 0, 0.0) / (M_PI * kR * kR);
}

// Runs the periodic turbulent pipe driven by G from the 1/7 power law at U0; returns U_b.
double run_turbulent(GasRig& P, double U0, int steps) {
  test::set_power_law_profile(P.grid(), P.velocity().u, U0, kR);
  P.steps(steps);
  return bulk_velocity(P);
}

double blasius_gradient(double U, const GasSolverSettings& s) {
  const double Re = s.density * U * kD / s.viscosity;
  return 0.316 * std::pow(Re, -0.25) * s.density * U * U / (2 * kD);
}

} // namespace

TEST_CASE("gas grid: cut cells of the H-V bend from the shared geometry") {
  const PipeSystem pipe = build_single_bend_pipe(kD, 0.5, 0.05, 1.0);
  FluidGridOptions o;
  const FluidGrid g = build_fluid_grid(pipe, o);
  // Only cells in or cut by the pipe are stored: about 10 % of the bounding box.
  const double box = double(g.dims[0]) * g.dims[1] * g.dims[2];
  CHECK(double(g.n_fluid) < 0.15 * box);
  CHECK(g.n_fluid > 25000);
  // Face fractions resolve the circle: open inlet area vs pi R^2, fluid volume vs the
  // pipe volume (legs + torus section), both far better than a staircase (~5 %).
  CHECK(g.inlet_area == doctest::Approx(M_PI * kR * kR).epsilon(0.002));
  CHECK(g.outlet_area == doctest::Approx(M_PI * kR * kR).epsilon(0.002));
  const double volume = M_PI * kR * kR * (1.5 + 0.05 * M_PI / 2);
  CHECK(g.fluid_volume == doctest::Approx(volume).epsilon(0.005));
  CHECK(g.walls.size() > 0);
}

TEST_CASE("gas grid: V-H and H-H bends (other axis pairs) and a rejected oblique inlet") {
  // V-H: vertical upward inlet turning horizontal; H-H: bend in the horizontal plane.
  struct Case {
    Vec3 axis, turn;
  };
  for (const Case& k : {Case{Vec3(0, 0, 1), Vec3(1, 0, 0)}, Case{Vec3(1, 0, 0), Vec3(0, 1, 0)}}) {
    const PipeSystem pipe = build_single_bend_pipe(kD, 0.1, 0.05, 0.2, k.axis, k.turn);
    const FluidGrid g = build_fluid_grid(pipe, FluidGridOptions{});
    CHECK(g.inlet_axis == (k.axis.z() != 0 ? 2 : 0));
    CHECK(g.outlet_axis == (k.turn.x() != 0 ? 0 : 1));
    CHECK(g.inlet_area == doctest::Approx(M_PI * kR * kR).epsilon(0.002));
    CHECK(g.outlet_area == doctest::Approx(M_PI * kR * kR).epsilon(0.002));
    CHECK(g.fluid_volume ==
          doctest::Approx(M_PI * kR * kR * (0.3 + 0.05 * M_PI / 2)).epsilon(0.005));
    GasRig gas(pipe, GasSolverSettings{});
    for (int n = 0; n < 5; ++n) {
      const GasStepReport& r = gas.step();
      CHECK(std::abs(r.outlet_flux - r.inlet_flux) < 1e-3 * r.inlet_flux);
    }
  }
  PipeSegmentSpec leg;
  leg.length = 0.2;
  const PipeSystem oblique = build_pipe(kD, Vec3(0, 0, 0), Vec3(1, 1, 0).normalized(), {leg}, 0);
  CHECK_THROWS_AS(build_fluid_grid(oblique, FluidGridOptions{}), std::invalid_argument);
}

TEST_CASE("gas: laminar pipe flow at Re = 100 against Poiseuille (10 cells per diameter)") {
  // Reference: Hagen-Poiseuille, u_centre = 2 U, dp/dx = 32 mu U / D^2.
  GasSolverSettings s;
  s.turbulence = TurbulenceModel::laminar;
  s.inlet_velocity = 1.0;                   // velocity scale (no inlet: periodic)
  s.viscosity = s.density * 1.0 * kD / 100; // Re = rho U D / mu = 100 for U = 1
  s.dt = 2e-3;                              // viscous time step limit is 4e-3 s here
  s.cell_size = kD / 10;
  const double G = 32 * s.viscosity * 1.0 / (kD * kD);
  auto P = make_periodic(s, true, G);
  double Ub_prev = 0;
  for (int n = 0; n < 1250; ++n) { // 2.5 s = 12 decay times of the slowest viscous mode
    P->step();
    if (n == 1199) Ub_prev = bulk_velocity(*P);
  }
  const double Ub = bulk_velocity(*P);
  CHECK(std::abs(Ub - Ub_prev) < 1e-3 * Ub); // steady
  const double uc = gas_sample_velocity(P->grid(), P->velocity(), Vec3(0.02, 0, 0)).x();
  MESSAGE("laminar: U_b = " << Ub << ", u_c / U_b = " << uc / Ub << ", G / (32 mu U_b / D^2) = "
                            << G / (32 * s.viscosity * Ub / (kD * kD)));
  CHECK(uc / Ub == doctest::Approx(2.0).epsilon(0.03));
  CHECK(G == doctest::Approx(32 * s.viscosity * Ub / (kD * kD)).epsilon(0.05));
}

TEST_CASE("gas: turbulent pipe friction against Blasius on the default 5 mm grid") {
  // Reference: Blasius f = 0.316 Re^-0.25, dp/dx = f rho U^2 / (2 D) (38.6 Pa/m at
  // 11.9 m/s). The pipe is driven by the Blasius gradient at 11.9 m/s; the model's bulk
  // velocity follows, and the driving gradient is compared with Blasius at that velocity.
  GasSolverSettings s; // air, mixing length, 5 mm cells, dt = 5e-4
  s.inlet_velocity = 11.9;
  const double G = blasius_gradient(11.9, s);
  CHECK(G == doctest::Approx(38.6).epsilon(0.01));
  auto P = make_periodic(s, false, G);
  // 1.5 s: about 7 relaxation times of the bulk flow
  const double Ub_prev = run_turbulent(*P, 11.9, 2800);
  P->steps(200);
  const double Ub = bulk_velocity(*P);
  CHECK(std::abs(Ub - Ub_prev) < 2e-3 * Ub);
  const double ref = blasius_gradient(Ub, s);
  MESSAGE("turbulent: U_b = " << Ub << " m/s, dp/dx = " << G << " Pa/m, Blasius(U_b) = " << ref
                              << " Pa/m, ratio " << G / ref);
  // 10 %: the spread of smooth-pipe friction correlations at Re ~ 4e4 (Blasius, Prandtl-
  // Karman, Colebrook agree within ~3 %) plus the wall function's known grid dependence
  CHECK(G == doctest::Approx(ref).epsilon(0.10));
  CHECK(Ub == doctest::Approx(11.9).epsilon(0.1));
  // a turbulent (flat) profile: centreline / bulk ~ 1.2, not the laminar 2
  const double uc = gas_sample_velocity(P->grid(), P->velocity(), Vec3(0.02, 0, 0)).x();
  CHECK(uc / Ub > 1.1);
  CHECK(uc / Ub < 1.35);
}

TEST_CASE("gas: turbulent pipe friction stays within 15 % of Blasius on 2.5 and 8 mm cells") {
  // Same reference and drive as above on a finer and a coarser grid (the wall function must
  // not depend on where the cut faces happen to sit). The periodic pipe is 4 / 6 cells long.
  for (const double h : {0.0025, 0.008}) {
    GasSolverSettings s;
    s.inlet_velocity = 11.9;
    s.cell_size = h;
    const double G = blasius_gradient(11.9, s);
    auto P = make_periodic(s, false, G, h == 0.0025 ? 0.01 : 0.048);
    const double Ub = run_turbulent(*P, 11.9, 3000);
    const double ref = blasius_gradient(Ub, s);
    MESSAGE("h = " << h << ": U_b = " << Ub << " m/s, dp/dx / Blasius(U_b) = " << G / ref);
    CHECK(G == doctest::Approx(ref).epsilon(0.15));
  }
}

TEST_CASE("gas: mass conservation and a bounded flow at 16 m/s, dt 5e-4 (CFL 1.6) for 1 s") {
  // Reference: continuity (outlet volume flow = inlet within 0.1 % at every step, cell
  // divergence below the solver tolerance) and stability over 1 s simulated time.
  GasSolverSettings s;
  s.inlet_velocity = 16.0;
  GasRig gas(short_hv_bend(), s);
  const FluidGrid& g = gas.grid();
  double worst_mass = 0, worst_div = 0, worst_res = 0, max_cfl = 0, p_in_early = 0;
  int max_sub = 0;
  const int steps = 2000;
  for (int n = 0; n < steps; ++n) {
    const GasStepReport& r = gas.step();
    worst_mass = std::max(worst_mass, std::abs(r.outlet_flux - r.inlet_flux) / r.inlet_flux);
    worst_div = std::max(worst_div, r.max_divergence);
    worst_res = std::max(worst_res, r.poisson_residual);
    max_cfl = std::max(max_cfl, r.max_cfl);
    max_sub = std::max(max_sub, r.convective_substeps);
    if (n == steps / 2) p_in_early = gas_sample_pressure(g, gas.pressure(), Vec3(0.01, 0, 0));
    REQUIRE(std::isfinite(r.outlet_flux));
  }
  const double p_in = gas_sample_pressure(g, gas.pressure(), Vec3(0.01, 0, 0));
  const double dp = gas_inlet_pressure(g, gas.pressure());
  CHECK(dp > p_in);       // the inlet plane is upstream of x = 0.01
  CHECK(dp < 1.1 * p_in); // ... by one cell
  double umax = 0;
  const Vec3Array& u = gas.velocity().u;
  for (std::size_t q = 0; q < g.n_cells; ++q)
    umax = std::max({umax, std::abs(u.x[q]), std::abs(u.y[q]), std::abs(u.z[q])});
  MESSAGE("bend 16 m/s: worst |Qout-Qin|/Qin "
          << worst_mass << ", worst div " << worst_div << ", max CFL " << max_cfl << ", sub-steps "
          << max_sub << ", |u|max " << umax << ", p_in " << p_in);
  CHECK(g.inlet_cell.size() > 0);
  CHECK(worst_mass < 1e-3);
  CHECK(worst_div <= s.tolerance);
  CHECK(worst_res <= s.tolerance);
  CHECK(max_cfl > 1.5); // the step really runs at the paper's CFL
  CHECK(max_sub >= 2);  // ... with convective sub-steps
  CHECK(umax < 2.5 * s.inlet_velocity);
  CHECK(std::isfinite(p_in));
  CHECK(p_in > 0);
  CHECK(std::abs(p_in - p_in_early) < 0.1 * p_in); // settled, not drifting or growing
}

TEST_CASE("gas: 1 and 2 threads give bitwise identical fields") {
  // The short bend has ~6,700 cells, several blocks of 2048: the loops and the fixed-block
  // reductions really run in parallel at 2 threads; the 2-thread run also uses the flow
  // graph (independent systems side by side).
  GasSolverSettings s;
  s.inlet_velocity = 16.0;
  auto run = [&](int threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    auto gas = std::make_unique<GasRig>(short_hv_bend(), s);
    REQUIRE(gas->grid().n_cells > 2 * 2048);
    for (int n = 0; n < 15; ++n)
      gas->step(threads > 1);
    return gas;
  };
  const auto a = run(1), b = run(2);
  const std::size_t bytes = a->pressure().p.size() * sizeof(double);
  const Vec3Array &ua = a->velocity().u, &ub = b->velocity().u;
  CHECK(std::memcmp(ua.x.data(), ub.x.data(), bytes) == 0);
  CHECK(std::memcmp(ua.y.data(), ub.y.data(), bytes) == 0);
  CHECK(std::memcmp(ua.z.data(), ub.z.data(), bytes) == 0);
  CHECK(std::memcmp(a->pressure().p.data(), b->pressure().p.data(), bytes) == 0);
  CHECK(std::memcmp(a->turbulence().nu_t.data(), b->turbulence().nu_t.data(), bytes) == 0);
}

TEST_CASE("gas: traditional model with uniform eps_g < 1 equals the simplified model") {
  // With a uniform eps_g the traditional equations reduce exactly to the simplified ones
  // (eps cancels); its gas volume flow is eps U A at the inlet and at the outlet.
  GasSolverSettings s;
  s.inlet_velocity = 11.9;
  auto run = [&](GasModel m, double eps, double& worst_mass) {
    GasSolverSettings t = s;
    t.model = m;
    auto gas = std::make_unique<GasRig>(short_hv_bend(), t);
    std::fill(gas->volume_fraction().eps_g.begin(), gas->volume_fraction().eps_g.end(), eps);
    gas->volume_fraction().eps_g_prev = gas->volume_fraction().eps_g;
    worst_mass = 0;
    for (int n = 0; n < 40; ++n) {
      const GasStepReport& r = gas->step();
      worst_mass = std::max(worst_mass, std::abs(r.outlet_flux - r.inlet_flux) / r.inlet_flux);
      CHECK(r.inlet_flux == doctest::Approx(eps * 11.9 * gas->grid().inlet_area).epsilon(1e-12));
      CHECK(r.max_divergence <= t.tolerance);
    }
    return gas;
  };
  double m_simple = 0, m_trad = 0;
  const auto a = run(GasModel::simplified, 1.0, m_simple);
  const auto b = run(GasModel::traditional, 0.8, m_trad);
  CHECK(m_simple < 1e-3);
  CHECK(m_trad < 1e-3);
  double du = 0, umax = 0;
  const Vec3Array &ua = a->velocity().u, &ub = b->velocity().u;
  for (std::size_t q = 0; q < a->grid().n_cells; ++q) {
    du = std::max(du, std::abs(ua.x[q] - ub.x[q]) + std::abs(ua.z[q] - ub.z[q]));
    umax = std::max(umax, std::abs(ua.x[q]));
  }
  CHECK(du < 1e-3 * umax); // same flow (up to the solver tolerance)
}

TEST_CASE("gas: traditional model mass balance with eps_g varying in space and time") {
  // Reference: d/dt (integral of eps_g) + (eps u)_out - (eps u)_in = 0 (gas continuity).
  GasSolverSettings s;
  s.model = GasModel::traditional;
  s.inlet_velocity = 11.9;
  GasRig gas(short_hv_bend(), s);
  const FluidGrid& g = gas.grid();
  GasVolumeFraction& vf = gas.volume_fraction();
  for (int n = 0; n < 30; ++n) {
    // a particle cloud moving through the inlet leg and filling up (eps down to 0.7);
    // the stage keeps eps_g_prev (the previous step's eps_g) itself
    const std::vector<double> before = vf.eps_g;
    CHECK(vf.eps_g_prev == before);
    const double xc = 0.02 + 10.0 * (n + 1) * s.dt, amp = 0.3 * (n + 1) / 30.0;
    for (std::size_t q = 0; q < g.n_fluid; ++q) {
      const double x = g.origin[0] + (g.ci[q] + 0.5) * g.h;
      vf.eps_g[q] = 1.0 - amp * std::exp(-std::pow((x - xc) / 0.01, 2));
    }
    const GasStepReport& r = gas.step();
    double dvol = 0;
    for (std::size_t q = 0; q < g.n_fluid; ++q)
      dvol += g.volume_fraction[q] * g.h * g.h * g.h * (vf.eps_g[q] - before[q]) / s.dt;
    CHECK(r.max_divergence <= s.tolerance);
    CHECK(std::abs(r.inlet_flux - r.outlet_flux - dvol) < 1e-3 * r.inlet_flux);
    if (n == 5) CHECK(std::abs(dvol) > 1e-3 * r.inlet_flux); // the test has teeth
  }
}

TEST_CASE("gas settings: scene-key values round-trip") {
  for (GasModel m : {GasModel::simplified, GasModel::traditional})
    CHECK(gas_model_from_string(to_string(m)) == m);
  for (TurbulenceModel m :
       {TurbulenceModel::laminar, TurbulenceModel::mixing_length, TurbulenceModel::k_epsilon})
    CHECK(turbulence_model_from_string(to_string(m)) == m);
  for (InletProfile m : {InletProfile::uniform, InletProfile::developed})
    CHECK(inlet_profile_from_string(to_string(m)) == m);
  CHECK(!gas_model_from_string("none"));
  CHECK(!turbulence_model_from_string("k-epsilon"));
  CHECK(!inlet_profile_from_string("parabolic"));
}

TEST_CASE("gas: gravity only adds the hydrostatic pressure rho g dz") {
  // Reference: constant-density flow, so rho g is balanced by a hydrostatic pressure and
  // the velocity does not change. Vertical 0.2 m pipe (upward flow), 100 steps.
  PipeSegmentSpec leg;
  leg.length = 0.2;
  const PipeSystem pipe = build_pipe(kD, Vec3(0, 0, 0), Vec3(0, 0, 1), {leg}, 0);
  GasSolverSettings s;
  s.inlet_velocity = 5.0;
  s.inlet_profile = InletProfile::developed;
  auto run = [&](double g) {
    GasSolverSettings t = s;
    t.gravity = Vec3(0, 0, -g);
    auto gas = std::make_unique<GasRig>(pipe, t);
    gas->steps(100);
    return gas;
  };
  const auto a = run(0.0), b = run(9.81);
  const FluidGrid& g = a->grid();
  double du = 0, dp_err = 0;
  const double z_out = g.origin[2] + (g.ck[g.outlet_cell[0]] + 0.5) * g.h; // ghost centre
  for (std::size_t q = 0; q < g.n_fluid; ++q) {
    du = std::max(du, std::abs(a->velocity().u.z[q] - b->velocity().u.z[q]));
    const double z = g.origin[2] + (g.ck[q] + 0.5) * g.h;
    const double hydro = s.density * 9.81 * (z_out - z);
    dp_err = std::max(dp_err, std::abs(b->pressure().p[q] - a->pressure().p[q] - hydro));
  }
  CHECK(du < 1e-3 * s.inlet_velocity);
  CHECK(dp_err < 0.01 * s.density * 9.81 * 0.2); // within 1 % of the hydrostatic head
}
