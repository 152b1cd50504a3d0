// SPDX-License-Identifier: MIT
// Near-wall coupling (docs/coupling.md, "The wall layer"; docs/gas.md, "Wall model"): what a
// particle next to the wall sees, on the solver's own developed flow, never on a hand-set
// friction velocity.
#include "engine/core/gas_stage.hpp"
#include "engine/run/coupling_summary.hpp"
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "support.hpp"
#include "systems/coupling/interpolation.hpp"
#include "systems/gas/gas_sampling.hpp"
#include "systems/gas/wall_function.hpp"
#include "systems/gas/wall_model.hpp"
#include <cmath>
#include <cstring>
#include <doctest/doctest.h>
#include <hdf5.h>
#include <numbers>
#include <random>

using namespace elbow;

namespace {

constexpr double kD = 0.05, kR = 0.025;

PipeSystem straight_pipe(double length) {
  return test::straight_pipe(kD, length);
}

// Runs a scene to its end with no files, progress or plots.
bool run_in_memory(Simulation& sim) {
  RunOptions options;
  options.progress = false;
  options.plots = false;
  return run(sim, options).completed;
}

double blasius_gradient(double U, const GasSolverSettings& s) {
  const double Re = s.density * U * kD / s.viscosity;
  return 0.316 * std::pow(Re, -0.25) * s.density * U * U / (2 * kD);
}

// A periodic straight pipe along x driven by the Blasius gradient at 11.9 m/s, developed
// from the 1/7 power law over 1.5 s (about 7 relaxation times of the bulk flow).
struct DevelopedPipe {
  GasSolverSettings s;
  PipeSystem pipe = straight_pipe(0.04);
  double G = 0;
  std::unique_ptr<GasRig> rig;
  DevelopedPipe() {
    s.inlet_velocity = 11.9;
    G = blasius_gradient(11.9, s);
    FluidGridOptions o;
    o.periodic = true;
    rig = std::make_unique<GasRig>(pipe, s, o);
    std::fill(rig->source().S.x.begin(), rig->source().S.x.end(), -G);
    test::set_power_law_profile(rig->grid(), rig->velocity().u, 11.9, kR);
    rig->steps(3000);
  }
  // The wall shear the solver's own momentum balance requires: in developed pipe flow
  // tau_w = G R / 2, so u_tau = sqrt(G R / (2 rho)).
  double u_tau() const { return std::sqrt(G * kR / (2 * s.density)); }
};

const DevelopedPipe& developed_pipe() {
  static const DevelopedPipe p; // one developed flow for every case of this file
  return p;
}

// The shortened H-V bend (0.1 m in, 0.3 m out) at 11.9 m/s from a developed inlet, run 0.25 s.
struct DevelopedBend {
  GasSolverSettings s = test::developed_inlet_gas();
  PipeSystem pipe = build_single_bend_pipe(kD, 0.1, 0.05, 0.3);
  std::unique_ptr<GasRig> rig;
  DevelopedBend() {
    rig = std::make_unique<GasRig>(pipe, s);
    rig->steps(500);
  }
  double nu() const { return s.viscosity / s.density; }
};

const DevelopedBend& developed_bend() {
  static const DevelopedBend b; // one developed bend flow for the cases of this file
  return b;
}

} // namespace

TEST_CASE("near wall: the gas a particle sees in a developed straight pipe follows the law of "
          "the wall for the solver's own wall shear") {
  // At y = 1.4, 2 and 3 mm from the wall, 72 angles round it, mid-period. Reference: the
  // log law u = u_tau (ln(E y+) / kappa) with u_tau from the driving gradient (~0.8 U at
  // 1.5 mm). 10 %: the log law's own spread against pipe data at y+ = 50-130 (~3 %) plus
  // the wall function's grid dependence (the friction factor itself is within 10 % of Blasius).
  const DevelopedPipe& P = developed_pipe();
  const FluidGrid& g = P.rig->grid();
  const double nu = P.s.viscosity / P.s.density, ut = P.u_tau();
  MESSAGE("u_tau from the momentum balance: " << ut << " m/s");
  for (double y : {0.0014, 0.002, 0.003}) {
    Vec3Array x;
    for (int k = 0; k < 72; ++k) {
      const double th = 2 * std::numbers::pi * (k + 0.5) / 72;
      x.push_back(Vec3(0.02, (kR - y) * std::cos(th), (kR - y) * std::sin(th)));
    }
    Vec3Array v;
    interpolate_gas_velocity(g, P.pipe, P.rig->velocity().u, nu, x, v);
    const double law = wall_law::speed_at(y, ut, nu);
    double worst = 0, mean = 0, lo = 1e9, hi = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double r = v.get(k).norm() / law;
      worst = std::max(worst, std::abs(r - 1));
      mean += r / double(x.size());
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    MESSAGE("y = " << y * 1e3 << " mm: law " << law << " m/s; seen / law mean " << mean
                   << ", range " << lo << " - " << hi);
    CHECK(worst < 0.10);
  }
  // And the resolved field at the wall model's reference distance (where the law is inverted)
  for (double cells : {1.0, 1.5, 2.0}) {
    const double y = cells * g.h;
    double mean = 0;
    for (int k = 0; k < 72; ++k) {
      const double th = 2 * std::numbers::pi * (k + 0.5) / 72;
      double vx = 0;
      interpolate_face_component(g, 0, P.rig->velocity().u.x,
                                 Vec3(0.02, (kR - y) * std::cos(th), (kR - y) * std::sin(th)), vx);
      mean += vx / 72;
    }
    const double law = wall_law::speed_at(y, ut, nu);
    MESSAGE("resolved at " << cells << " h: " << mean << " m/s, law " << law);
    // At y_ref = 1.5 h the wall model inverts the law: the solver's own field there must be
    // the law's for the momentum balance's u_tau (1.2 % today; 5 %: the log law's spread
    // against pipe data, ~3 %, and the grid's). Nearer the wall it need not be.
    if (cells == 1.5) CHECK(std::abs(mean / law - 1) < 0.05);
  }
}

namespace {

// The wall-parallel speed at x over the law of the wall at x's wall distance, for the
// u_tau the wall model takes at x's own wall point from the cell-centre velocities (an
// interpolant independent of the particles' face interpolation). -1 outside [y_lo, y_hi].
struct WallSample {
  double y = -1, ratio = -1, law = 0;
};
WallSample wall_sample(const FluidGrid& g, const PipeSystem& pipe, const Vec3Array& uc, double nu,
                       const Vec3& x, const Vec3& v, double y_lo, double y_hi) {
  WallSample s;
  const PipeWallPoint w = pipe_wall_query(pipe, x);
  const double y = -w.signed_distance;
  if (!(y >= y_lo && y <= y_hi)) return s;
  const Vec3& n = w.normal;
  const double ut = wall_model::gas_friction_velocity(g, uc, x - y * n, n, nu);
  s.y = y;
  s.law = wall_law::speed_at(y, ut, nu);
  s.ratio = (v - v.dot(n) * n).norm() / s.law;
  return s;
}

} // namespace

TEST_CASE("near wall: 3 D past the H-V bend the gas a particle sees follows the wall law for "
          "the local u_tau") {
  // The bend's own developed flow (shortened H-V bend, 0.1 m in, 0.3 m out, 0.25 s), at
  // y = 1.4, 2 and 3 mm, 72 angles round the vertical leg 3 D past the bend exit, where the
  // profile is skewed towards the outer wall and u_tau varies round the wall. Reference: the
  // law of the wall at y for the local u_tau of the wall model (the resolved cell-centre
  // velocity 1.5 h off the wall at the same wall point). 10 %: the two interpolants (face
  // B-splines for the particle, trilinear cell centres for the reference) differ by up to
  // ~5 % in the bend's sheared flow.
  const DevelopedBend& bend = developed_bend();
  const PipeSystem& pipe = bend.pipe;
  const FluidGrid& g = bend.rig->grid();
  const double nu = bend.nu();
  const auto& uc = bend.rig->world().get<GasCellVelocity>().uc;
  const double xa = 0.15, z = 0.05 + 3 * kD; // outlet leg axis x = 0.15, flow +z
  double lo = 1e9, hi = 0, ut_lo = 1e9, ut_hi = 0;
  for (double y : {0.0014, 0.002, 0.003}) {
    Vec3Array x;
    for (int k = 0; k < 72; ++k) {
      const double th = 2 * std::numbers::pi * (k + 0.5) / 72;
      x.push_back(Vec3(xa + (kR - y) * std::cos(th), (kR - y) * std::sin(th), z));
    }
    Vec3Array v;
    const InterpolationReport rep =
        interpolate_gas_velocity(g, pipe, bend.rig->velocity().u, nu, x, v);
    CHECK(rep.wall_function == x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
      const WallSample w = wall_sample(g, pipe, uc, nu, x.get(k), v.get(k), 0, 1);
      lo = std::min(lo, w.ratio);
      hi = std::max(hi, w.ratio);
      const double ut = w.law / wall_law::speed_at(y, 1.0, nu); // rough: scale of u_tau
      ut_lo = std::min(ut_lo, ut);
      ut_hi = std::max(ut_hi, ut);
    }
  }
  MESSAGE("3 D past the bend: seen / wall law "
          << lo << " - " << hi << "; wall-law speed at 1-3 mm varies " << ut_hi / ut_lo
          << "x round the wall");
  CHECK(ut_hi / ut_lo > 1.2); // a skewed flow: the check is not a uniform one
  CHECK(lo > 0.9);
  CHECK(hi < 1.1);
}

TEST_CASE("near wall: the batched gas states are gas_state_at's, bit for bit, in the bend's own "
          "flow") {
  // The coupling refresh evaluates particles gas_state_batch at a time, the wall layer's
  // law-of-the-wall inversions side by side (gas_states_at). On the shortened H-V bend's
  // developed flow, 4,000 random points in the pipe (about half within the 7.5 mm wall
  // layer), in batches of 1, 7 and 64: every field of every point and the counts equal.
  const DevelopedBend& bend = developed_bend();
  const GasRig& gas = *bend.rig;
  const FluidGrid& g = gas.grid();
  Vec3Array grad_p;
  face_pressure_gradient(g, gas.pressure().p, grad_p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> bx(-0.01, 0.18), by(-kR, kR), bz(-kR, 0.36);
  std::vector<Vec3> x;
  while (x.size() < 4000) {
    const Vec3 p(bx(rng), by(rng), bz(rng));
    if (pipe_signed_distance(bend.pipe, p) < 0) x.push_back(p);
  }
  InterpolationReport one;
  std::vector<GasAtPoint> scalar;
  for (const Vec3& p : x)
    scalar.push_back(gas_state_at(g, bend.pipe, gas.velocity().u, grad_p, bend.nu(), p, one));
  auto same = [](const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (std::size_t batch : {std::size_t(1), std::size_t(7), gas_state_batch}) {
    InterpolationReport many;
    std::vector<GasAtPoint> batched(x.size());
    for (std::size_t k = 0; k < x.size(); k += batch)
      gas_states_at(g, bend.pipe, gas.velocity().u, grad_p, bend.nu(), x.data() + k,
                    std::min(batch, x.size() - k), batched.data() + k, many);
    int mismatched = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const GasAtPoint &a = scalar[k], &b = batched[k];
      if (!same(a.velocity, b.velocity) || !same(a.grad_p, b.grad_p) ||
          std::memcmp(&a.wall_distance, &b.wall_distance, sizeof(double)) != 0 ||
          !same(a.wall_normal, b.wall_normal))
        ++mismatched;
    }
    CHECK(mismatched == 0);
    CHECK(many.wall_function == one.wall_function);
    CHECK(many.no_friction_velocity == one.no_friction_velocity);
    CHECK(many.no_fluid_face == one.no_fluid_face);
  }
  MESSAGE(one.wall_function << " of " << x.size() << " points in the wall layer");
  CHECK(one.wall_function > 1000);            // the batched inversion is exercised
  CHECK(one.wall_function < x.size() - 1000); // and the points beyond the layer
}

TEST_CASE("near wall: tracers 1-4 mm from the wall move with the wall-law gas in every leg") {
  // The coupled H-V case with light tracers (radius 0.5 mm, 1 kg/m^3: they follow the gas
  // within tau_p = rho_p d^2 / (18 mu) = 3 ms), no gravity, 0.002 kg/(m^2 s) (~1,500 tracers), 0.3
  // s, soft contacts (G = 1e3 Pa: ~14 steps of 5e-6 s per collision at 15 m/s). At the end every
  // tracer 1-4 mm from the wall in the inlet leg and past the bend is checked against the
  // law of the wall at its distance, for the wall model's local u_tau: the gas it sees
  // (each within 15 %) and its own velocity (the leg's mean within 15 %, none below 0.4:
  // nothing stalls). Before the near-wall fix 70 % of those past the bend saw less than
  // 0.4 U.
  Simulation sim(test::scene("scenes/hv_bend.toml",
                             {"scene.duration=0.3", "scene.gravity=[0.0, 0.0, 0.0]",
                              "material.particle.density=1", "material.particle.shear_modulus=1e3",
                              "material.wall.shear_modulus=1e3", "inlet.particle_radius=0.0005",
                              "inlet.mass_flux=0.002", "inlet.velocity=10", "probe[0].t_start=0.2",
                              "probe[1].t_start=0.2", "probe[2].t_start=0.2"}));
  REQUIRE(run_in_memory(sim));
  const World& w = sim.world();
  const FluidGrid& g = w.get<FluidGrid>();
  const PipeSystem& pipe = *w.get<Walls>().pipe;
  const FrozenGasField& field = w.get<FrozenGasField>();
  const ParticleState& st = w.get<ParticleState>();
  const double nu = 1.8e-5 / 1.225;
  Vec3Array seen;
  interpolate_gas_velocity(g, pipe, field.u, nu, st.position, seen);
  struct Leg {
    std::string name;
    int count = 0;
    double seen_lo = 1e9, seen_hi = 0, own_mean = 0, own_lo = 1e9;
  };
  Leg legs[2] = {{"inlet leg"}, {"past the bend"}};
  for (std::size_t p = 0; p < st.size(); ++p) {
    const Vec3 x = st.position.get(p);
    const int leg = x.x() < 0.5 && x.z() < 0.03 ? 0 : x.z() > 0.1 ? 1 : -1;
    if (leg < 0) continue;
    const WallSample a = wall_sample(g, pipe, field.uc, nu, x, seen.get(p), 1e-3, 4e-3);
    if (a.y < 0) continue;
    const WallSample b = wall_sample(g, pipe, field.uc, nu, x, st.velocity.get(p), 1e-3, 4e-3);
    Leg& l = legs[leg];
    ++l.count;
    l.seen_lo = std::min(l.seen_lo, a.ratio);
    l.seen_hi = std::max(l.seen_hi, a.ratio);
    l.own_mean += b.ratio;
    l.own_lo = std::min(l.own_lo, b.ratio);
  }
  for (Leg& l : legs) {
    l.own_mean /= std::max(1, l.count);
    MESSAGE(l.name << ": " << l.count << " tracers 1-4 mm from the wall; seen / law " << l.seen_lo
                   << " - " << l.seen_hi << "; own speed / law mean " << l.own_mean << ", lowest "
                   << l.own_lo);
    CHECK(l.count >= 50);
    CHECK(l.seen_lo > 0.85);
    CHECK(l.seen_hi < 1.15);
    CHECK(l.own_mean == doctest::Approx(1.0).epsilon(0.15));
    CHECK(l.own_lo > 0.4);
  }
}

TEST_CASE("near wall: the face momentum equations receive exactly the force the particles felt, "
          "in both models, with particles against the wall") {
  // The coupled H-V case over 0.2 s (particles from 0.1 s: the rope lies on the bottom of the
  // inlet leg and slides along the bend's outer wall). Per gas step, what the face momentum
  // equations received of S (integrated over the active faces that carry it) against the
  // force the particles felt over the interval whose reaction it was. Reference: Newton's
  // third law. 1e-10 relative: round-off of sums over ~1e4 faces and ~1e3 particles is
  // ~1e-14; a cell no face reads (a sliver) would lose its share (~1e-3 here).
  for (const std::string model : {"simplified", "traditional"}) {
    Simulation sim(
        test::scene("scenes/hv_bend.toml", {"scene.duration=0.2", "gas.model=" + model}));
    REQUIRE(run_in_memory(sim));
    const World& w = sim.world();
    const FluidGrid& g = w.get<FluidGrid>();
    const FaceSourceMap& map = g.source_map;
    MESSAGE(model << ": sliver cells whose share moved to a neighbour (x, y, z): "
                  << map.redirected[0] << ", " << map.redirected[1] << ", " << map.redirected[2]
                  << "; unreachable "
                  << map.unreachable[0] + map.unreachable[1] + map.unreachable[2]);
    CHECK(map.redirected[0] + map.redirected[1] + map.redirected[2] > 0); // slivers exist
    std::size_t touching = 0;
    const WallContacts& wc = w.get<WallContacts>();
    for (std::size_t p = 0; p < w.get<ParticleState>().size() && p < wc.particles(); ++p)
      touching += wc.max_overlap[p] > 0.0;
    CHECK(touching > 10);
    std::vector<std::string> warnings;
    const nlohmann::json c = coupling_summary(w, 0.0, warnings);
    MESSAGE(model << ": " << touching << " particles on the wall at the end; received vs felt "
                  << c["received_vs_felt_relative"].get<double>() << " over "
                  << c["received_vs_felt_gas_steps"].get<std::size_t>() << " gas steps");
    CHECK(c["received_vs_felt_gas_steps"].get<std::size_t>() >= 190);
    // The check can fail: the former face source, 0.5 (S_c + S_m) on every active face,
    // reads no sliver and counts a cut cell's source with the face's full volume.
    const GasMomentumSource& src = w.get<GasMomentumSource>();
    Vec3 former = Vec3::Zero(), mapped = Vec3::Zero();
    const double h3 = g.h * g.h * g.h;
    for (int a = 0; a < 3; ++a)
      for (std::size_t f = 0; f < g.n_cells; ++f) {
        if (!g.active[a][f]) continue;
        const std::int32_t m = g.nb[dir_minus(a)][f];
        former[a] += h3 * 0.5 * (src.S.component(a)[f] + src.S.component(a)[m]);
      }
    for (std::size_t q = 0; q < g.n_fluid; ++q)
      mapped += g.volume_fraction[q] * h3 * src.S.get(q);
    const double former_error = (former - mapped).norm() / mapped.norm();
    MESSAGE(model << ": the former face source received " << former_error
                  << " (relative) more or less than the deposited S of the last interval");
    CHECK(former_error > 1e-4);
    CHECK(c["received_vs_felt_relative"].get<double>() < 1e-10);
  }
}

TEST_CASE("near wall: the particle snapshots of a coupled run carry the gas each particle sees "
          "and the slip") {
  // What a user colours by in ParaView: gas_velocity (from the particle's last gas-state
  // evaluation) and slip = gas_velocity - velocity, in particles.h5 and its XDMF index.
  const std::string out = test::temp_dir("near_wall_snapshots");
  Simulation sim(test::scene("scenes/hv_bend.toml", {"scene.duration=0.15"}));
  RunOptions options;
  options.out_dir = out;
  options.progress = false;
  options.plots = false;
  REQUIRE(run(sim, options).completed);
  const std::string xdmf = test::read_file(out + "/particles.xdmf");
  CHECK(xdmf.find("Attribute Name=\"gas_velocity\"") != std::string::npos);
  CHECK(xdmf.find("Attribute Name=\"slip\"") != std::string::npos);
  const hid_t f = H5Fopen((out + "/particles.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  auto read = [&](const char* name) {
    std::vector<double> v;
    const hid_t set = H5Dopen2(f, (std::string("snapshots/000002/") + name).c_str(), H5P_DEFAULT);
    if (set < 0) return v;
    const hid_t space = H5Dget_space(set);
    v.resize(std::size_t(H5Sget_simple_extent_npoints(space)));
    H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(set);
    return v;
  };
  const std::vector<double> gas = read("gas_velocity"), slip = read("slip"), v = read("velocity");
  H5Fclose(f);
  REQUIRE(!v.empty());
  REQUIRE(gas.size() == v.size());
  REQUIRE(slip.size() == v.size());
  double worst = 0, mean_gas = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    worst = std::max(worst, std::abs(slip[k] - (gas[k] - v[k])));
    if (k % 3 == 0) mean_gas += gas[k] / double(v.size() / 3);
  }
  CHECK(worst == 0.0);
  const std::size_t count = v.size() / 3;
  MESSAGE(count << " particles at t = 0.15 s (the last snapshot), mean gas velocity seen along x "
                << mean_gas);
  CHECK(mean_gas > 5.0); // they see the gas (11.9 m/s bulk), not zeros
}
