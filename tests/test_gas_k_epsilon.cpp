// SPDX-License-Identifier: MIT
// The k-epsilon closure (docs/gas.md, "k-epsilon") on the solver's own developed flows:
// friction against Blasius, the log-layer equilibrium of k, epsilon and nu_t next to the
// wall cells, positivity through a step change of the inlet speed, and bitwise 1 = 2 threads
// on the parallel path.
#include "engine/core/gas_stage.hpp"
#include "support.hpp"
#include "systems/gas/gas_sampling.hpp"
#include "systems/gas/k_epsilon.hpp"
#include "systems/gas/wall_function.hpp"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <doctest/doctest.h>
#include <memory>
#include <string>
#include <tbb/global_control.h>

using namespace elbow;

namespace {

constexpr double kD = 0.05, kR = 0.025;

double blasius_gradient(double U, const GasSolverSettings& s) {
  const double Re = s.density * U * kD / s.viscosity;
  return 0.316 * std::pow(Re, -0.25) * s.density * U * U / (2 * kD);
}

GasSolverSettings k_epsilon_settings(double U) {
  GasSolverSettings s;
  s.inlet_velocity = U;
  s.turbulence = TurbulenceModel::k_epsilon;
  return s;
}

// A periodic straight pipe along x driven by the Blasius gradient at 11.9 m/s, developed
// from the 1/7 power law and the inlet k, epsilon over 2 s (about 9 relaxation times of the
// bulk flow; k and epsilon relax faster, over R / u_tau ~ 0.04 s).
struct DevelopedKEpsilonPipe {
  GasSolverSettings s = k_epsilon_settings(11.9);
  double G = blasius_gradient(11.9, s);
  std::unique_ptr<GasRig> rig;
  double Ub_before = 0, Ub = 0;
  explicit DevelopedKEpsilonPipe(double h = 0.005) {
    s.cell_size = h;
    FluidGridOptions o;
    o.periodic = true;
    rig = std::make_unique<GasRig>(test::straight_pipe(kD, 8 * h), s, o);
    std::fill(rig->source().S.x.begin(), rig->source().S.x.end(), -G);
    test::set_power_law_profile(rig->grid(), rig->velocity().u, 11.9, kR);
    rig->steps(3800);
    Ub_before = bulk();
    rig->steps(200);
    Ub = bulk();
  }
  double bulk() const {
    return gas_plane_flux(rig->grid(), rig->velocity(), 0, 0.0) / (M_PI * kR * kR);
  }
  // The wall shear the solver's own momentum balance requires: tau_w = G R / 2.
  double u_tau() const { return std::sqrt(G * kR / (2 * s.density)); }
};

const DevelopedKEpsilonPipe& developed() {
  static const DevelopedKEpsilonPipe p;
  return p;
}

std::unique_ptr<GasRig> short_bend(const GasSolverSettings& s) {
  return std::make_unique<GasRig>(build_single_bend_pipe(kD, 0.1, 0.05, 0.2), s);
}

} // namespace

TEST_CASE("k-epsilon: developed pipe friction against Blasius on the default 5 mm grid") {
  // Reference: Blasius f = 0.316 Re^-0.25 at the model's own bulk velocity. 10 %: the spread
  // of smooth-pipe correlations at Re ~ 4e4 (~3 %) plus the wall function's grid dependence,
  // the tolerance the mixing length meets (tests/test_gas_solver.cpp).
  const DevelopedKEpsilonPipe& P = developed();
  CHECK(std::abs(P.Ub - P.Ub_before) < 2e-3 * P.Ub); // settled
  const double ref = blasius_gradient(P.Ub, P.s);
  MESSAGE("k-epsilon: U_b = " << P.Ub << " m/s, dp/dx / Blasius(U_b) = " << P.G / ref);
  CHECK(P.G == doctest::Approx(ref).epsilon(0.10));
  const double uc = gas_sample_velocity(P.rig->grid(), P.rig->velocity(), Vec3(0.02, 0, 0)).x();
  MESSAGE("centreline / bulk = " << uc / P.Ub);
  CHECK(uc / P.Ub > 1.1); // a turbulent profile (laminar: 2; pipe data at Re 4e4: ~1.22)
  CHECK(uc / P.Ub < 1.35);
  CHECK(P.rig->monitor().limiters.k_floor == 0);
  CHECK(P.rig->monitor().limiters.epsilon_floor == 0);
}

TEST_CASE("k-epsilon: next to the wall cells k, epsilon and nu_t are the log layer's") {
  // Reference: the log layer in equilibrium (production = dissipation) for the wall shear of
  // the solver's own momentum balance, u_tau = sqrt(G R / (2 rho)): k = u_tau^2 / sqrt(C_mu),
  // epsilon = u_tau^3 / (kappa y), nu_t = kappa u_tau y, at the first interior cells (wall
  // distance h to 1.6 h, the cells the wall cells' values feed). On 2.5 and 1.25 mm cells
  // these lie at y/R = 0.05-0.16, y+ 60-200, inside the log layer. Tolerance 15 %: the
  // shear stress there has fallen to (1 - y/R) = 0.84-0.95 of the wall's, which the log
  // layer leaves out. (On the 5 mm grid the first interior cells lie at y/R 0.2-0.3, at the
  // log layer's edge: k 0.85-0.93, epsilon 1.05, nu_t 0.7-0.8 of these values; docs/gas.md.)
  for (const double h : {0.0025, 0.00125}) {
    const DevelopedKEpsilonPipe P(h);
    const double ut = P.u_tau(), f = P.G / blasius_gradient(P.Ub, P.s);
    MESSAGE("h = " << h * 1e3 << " mm: dp/dx / Blasius(U_b) = " << f);
    CHECK(f == doctest::Approx(1.0).epsilon(0.10));
    const FluidGrid& g = P.rig->grid();
    const std::vector<double>& k = P.rig->energy().k;
    const std::vector<double>& eps = P.rig->dissipation().epsilon;
    const std::vector<double>& nut = P.rig->turbulence().nu_t;
    double rk = 0, re = 0, rn = 0;
    int n = 0;
    for (std::size_t c = 0; c < g.n_fluid; ++c) {
      const double y = g.wall_distance[c];
      if (g.near_wall[c] || y > 1.6 * h) continue;
      rk += k[c] / (ut * ut / std::sqrt(k_epsilon::C_mu));
      re += eps[c] / (ut * ut * ut / (wall_law::kappa * y));
      rn += nut[c] / (wall_law::kappa * ut * y);
      ++n;
    }
    REQUIRE(n >= 64);
    rk /= n;
    re /= n;
    rn /= n;
    MESSAGE("  " << n << " cells: k / k_log = " << rk << ", epsilon / eps_log = " << re
                 << ", nu_t / nu_t_log = " << rn);
    CHECK(rk == doctest::Approx(1.0).epsilon(0.15));
    CHECK(re == doctest::Approx(1.0).epsilon(0.15));
    CHECK(rn == doctest::Approx(1.0).epsilon(0.15));
  }
}

TEST_CASE("k-epsilon: k and epsilon stay positive through a step change of the inlet speed") {
  // The implicit upwind scheme with point-implicit destruction keeps every Jacobi iterate
  // positive for any dt: a doubled and then a quartered inlet speed (CFL 3.8 with
  // sub-stepped momentum convection, then a decaying flow) must leave k, epsilon > 0 in
  // every interior cell without the floors (they count each cell they raise).
  GasSolverSettings s = k_epsilon_settings(11.9);
  auto rig = short_bend(s);
  const auto check_positive = [&](const std::string& when) {
    // the unknowns: interior cells (the wall cells take the wall law's values)
    const FluidGrid& g = rig->grid();
    const auto& k = rig->energy().k;
    const auto& e = rig->dissipation().epsilon;
    double kmin = 1e300, emin = 1e300;
    for (std::size_t c = 0; c < g.n_fluid; ++c) {
      if (g.near_wall[c]) continue;
      if (!std::isfinite(k[c]) || !std::isfinite(e[c])) FAIL("non-finite k or epsilon at " << c);
      kmin = std::min(kmin, k[c]);
      emin = std::min(emin, e[c]);
    }
    MESSAGE(when << ": interior min k = " << kmin << ", min epsilon = " << emin);
    CHECK(kmin > 0);
    CHECK(emin > 0);
  };
  rig->steps(300);
  check_positive("11.9 m/s");
  rig->settings().inlet_velocity = 23.8;
  rig->steps(150);
  check_positive("step to 23.8 m/s");
  rig->settings().inlet_velocity = 3.0;
  rig->steps(150);
  check_positive("step to 3 m/s");
  CHECK(rig->monitor().limiters.k_floor == 0);
  CHECK(rig->monitor().limiters.epsilon_floor == 0);
  CHECK(rig->monitor().non_finite == 0);
}

TEST_CASE("k-epsilon: 1 and 2 threads give bitwise identical fields") {
  // ~6,700 cells: several blocks of 2048, so the transport sweeps and their reductions run
  // in parallel at 2 threads, and the 2-thread run uses the flow graph.
  const GasSolverSettings s = k_epsilon_settings(16.0);
  auto run = [&](int threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    auto gas = short_bend(s);
    REQUIRE(gas->grid().n_fluid > 2 * 2048);
    for (int n = 0; n < 15; ++n)
      gas->step(threads > 1);
    return gas;
  };
  const auto a = run(1), b = run(2);
  const auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
  };
  CHECK(same(a->energy().k, b->energy().k));
  CHECK(same(a->dissipation().epsilon, b->dissipation().epsilon));
  CHECK(same(a->turbulence().nu_t, b->turbulence().nu_t));
  CHECK(same(a->velocity().u.x, b->velocity().u.x));
  CHECK(same(a->velocity().u.z, b->velocity().u.z));
  CHECK(same(a->pressure().p, b->pressure().p));
}
