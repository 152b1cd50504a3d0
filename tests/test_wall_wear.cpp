// SPDX-License-Identifier: MIT
// Wall wear (docs/outputs.md, "Wall wear"): the erosion models against their closed-form
// features, the wall cells against the analytic pipe, single impacts at set angles against
// Finnie's angle dependence, and the H-V bend's wear map against the expectation of a
// dilute bend (its hotspot on the outer wall).
#include "components/pipe_wall_cells.hpp"
#include "engine/io/pipe_surface.hpp"
#include "engine/io/wear_output.hpp"
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "engine/run/summary.hpp"
#include "systems/erosion.hpp"
#include "tests/support.hpp"
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <numbers>

using namespace elbow;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

// The paper's H-V pipe: 0.5 m leg, 90 degree bend of R = 0.05 m turning up, 1.0 m leg.
PipeSystem hv_pipe() {
  return build_single_bend_pipe(0.05, 0.5, 0.05, 1.0, Vec3(1, 0, 0), Vec3(0, 0, 1));
}

// The angle (rad) in [lo, hi] where f peaks, on a grid of `step`.
template <class F>
double argmax(F&& f, double lo, double hi, double step) {
  double best = lo, value = -1e300;
  for (double a = lo; a <= hi; a += step)
    if (f(a) > value) value = f(a), best = a;
  return best;
}

} // namespace

TEST_CASE("Finnie's angle function: zero at grazing and normal incidence, continuous at "
          "tan a = 1/3, its maximum at tan 2a = 2/3") {
  using erosion::finnie_angle_function;
  CHECK(finnie_angle_function(0.0) == 0.0);
  CHECK(std::abs(finnie_angle_function(0.5 * pi)) < 1e-16);
  const double knee = std::atan(1.0 / 3.0); // where the two branches meet
  CHECK(finnie_angle_function(knee - 1e-9) ==
        doctest::Approx(finnie_angle_function(knee + 1e-9)).epsilon(1e-7));
  // d/da (sin 2a - 3 sin^2 a) = 2 cos 2a - 3 sin 2a = 0: a = atan(2/3) / 2 = 16.85 degrees
  const double peak = 0.5 * std::atan(2.0 / 3.0);
  CHECK(argmax(finnie_angle_function, 0.0, 0.5 * pi, 1e-5) == doctest::Approx(peak).epsilon(1e-4));
  // Q = m V^2 f / (4 p): 1 kg at 10 m/s and 30 degrees on p = 1 GPa
  CHECK(erosion::finnie_volume(1.0, 10.0, 30 * deg, 1e9) ==
        doctest::Approx(100.0 * std::cos(30 * deg) * std::cos(30 * deg) / 3.0 / 4e9));
}

TEST_CASE("Oka's model: g(90 degrees) = 1, its maximum where n1 (1 + Hv (1 - s)) = n2 Hv s, "
          "E90 at the reference speed and size") {
  for (double hv : {0.54, 1.0, 1.18, 1.77}) {
    CAPTURE(hv);
    CHECK(erosion::oka_angle_function(0.5 * pi, hv) == doctest::Approx(1.0));
    const double n1 = 0.71 * std::pow(hv, 0.14), n2 = 2.4 * std::pow(hv, -0.94);
    const double s = n1 * (1.0 + hv) / (hv * (n1 + n2)); // d ln g / da = 0
    auto g = [&](double a) { return erosion::oka_angle_function(a, hv); };
    CHECK(std::sin(argmax(g, 0.0, 0.5 * pi, 1e-5)) == doctest::Approx(s).epsilon(1e-4));
  }
  // Normal impact of 1 kg at V' = 104 m/s, D' = 326 um: 65 W^-0.12 mm^3
  CHECK(erosion::oka_volume(1.0, 326e-6, 104.0, 0.5 * pi, 1.0, 3.0) ==
        doctest::Approx(65e-9 * std::pow(3.0, -0.12)));
}

TEST_CASE("wall cells: the areas add up to the pipe's surface, every cell's centre maps back "
          "to it, the outer wall is at 0 degrees and the mesh lies on the wall") {
  const PipeSystem pipe = hv_pipe();
  const PipeWallCells cells = pipe_wall_cells(pipe);
  const double r = pipe.radius, R = 0.05;
  // 20 bands on the 0.5 m leg, 18 on the bend (5 degrees at most), 40 on the 1 m leg
  REQUIRE(cells.bands() == 20 + 18 + 40);
  REQUIRE(cells.cells() == cells.bands() * 32);
  double area = 0;
  for (double a : cells.area)
    area += a;
  // legs 2 pi r L, the torus section 2 pi r R theta (Pappus)
  CHECK(area == doctest::Approx(2 * pi * r * 1.5 + 2 * pi * r * R * 0.5 * pi).epsilon(1e-12));
  const double dtheta = 2 * pi / cells.around;
  for (std::size_t c = 0; c < cells.cells(); ++c) {
    const std::size_t band = c / 32, j = c % 32;
    const double s = 0.5 * (cells.ring_s[band] + cells.ring_s[band + 1]);
    const Vec3 x = wall_point_at(pipe, cells, s, (j + 0.5) * dtheta);
    // a point just inside the wall there: its wall query must land in the same cell
    const PipeWallPoint w = pipe_wall_query(pipe, x + 1e-4 * (centreline_at(pipe, s).point - x));
    REQUIRE(wall_cell_of(pipe, cells, w) == std::ptrdiff_t(c));
  }
  // the bend's outer and inner wall at 45 degrees (the bend turns up, its centre above it)
  const PipeSegment& bend = pipe.segments[1];
  const Vec3 radial = std::cos(pi / 4) * bend.radial_in + std::sin(pi / 4) * bend.axis_in;
  for (double side : {1.0, -1.0}) {
    const Vec3 wall = bend.bend_centre + (R + side * r) * radial;
    const PipeWallPoint w = pipe_wall_query(pipe, wall - side * 1e-4 * radial);
    const std::ptrdiff_t c = wall_cell_of(pipe, cells, w);
    REQUIRE(c >= 0);
    const WallCellPlace p = wall_cell_place(pipe, cells, std::size_t(c));
    CHECK(p.bend);
    CHECK(p.along == doctest::Approx(45.0).epsilon(0.06)); // the band's centre, +-2.5 degrees
    // the cells are centred on the first bend's outer wall, so on its inner wall too
    const double expected = side > 0 ? 0.0 : 180.0;
    CHECK(std::abs(std::remainder(p.around_deg - expected, 360.0)) < 1e-9);
  }
  // the surface mesh: one quad per cell, every point on the analytic wall
  const PipeSurface mesh = pipe_surface(pipe, cells);
  CHECK(mesh.quads.size() == cells.cells());
  CHECK(mesh.points.size() == cells.ring_s.size() * 32);
  double worst = 0;
  for (const Vec3& p : mesh.points)
    worst = std::max(worst, std::abs(pipe_signed_distance(pipe, p)));
  CHECK(worst < 1e-12);
}

TEST_CASE("one impact at a set angle: the angle, speeds and Finnie volume of that impact, and "
          "the Finnie maximum at 17 degrees over a sweep of angles") {
  // A sphere (r = 1.5 mm, Table 4) 0.1 mm from the wall of a straight pipe of D = 1 m, no
  // gravity, moving at 10 m/s at angle a to the wall, in the plane of the pipe axis: the wall
  // is flat to within r / R = 0.3 % over the contact and its normal is exactly radial on the
  // particle's path, and nothing acts before the contact, so the impact is seen at exactly
  // the speed and angle it was given (to rounding).
  const double r = 0.0015, R = 0.5, V = 10.0, gap = 1e-4;
  const double mass = 1123.0 * 4.0 / 3.0 * pi * r * r * r;
  const double p = 2.4e9;
  double best = 0, best_volume = -1;
  for (int a_deg = 1; a_deg <= 89; ++a_deg) {
    CAPTURE(a_deg);
    const double a = a_deg * deg;
    Simulation sim(
        test::scene("tests/scenes/pipe_leg.toml",
                    {"scene.gravity=[0.0, 0.0, 0.0]", "geometry.diameter=1.0",
                     fmt::format("particle[0].position=[0.2, 0.0, {:.17g}]", -(R - r - gap)),
                     fmt::format("particle[0].velocity=[{:.17g}, 0.0, {:.17g}]", V * std::cos(a),
                                 -V * std::sin(a))}));
    const WallWear& wear = sim.world().get<WallWear>();
    for (int k = 0; k < 2000 && wear.total_impacts == 0; ++k)
      REQUIRE(sim.advance(1));
    REQUIRE(wear.total_impacts == 1);
    double volume = 0, vn = 0, vt = 0;
    std::uint64_t bin_count = 0;
    for (std::size_t c = 0; c < wear.impacts.size(); ++c) {
      volume += wear.finnie_volume[c];
      vn += wear.normal_speed_sum[c];
      vt += wear.tangential_speed_sum[c];
      bin_count += wear.angle_count[c * WallWear::angle_bins + std::size_t(a_deg / 10)];
    }
    CHECK(vn == doctest::Approx(V * std::sin(a)).epsilon(1e-12));
    CHECK(vt == doctest::Approx(V * std::cos(a)).epsilon(1e-12));
    if (a_deg % 10 != 0) CHECK(bin_count == 1); // (on a bin edge rounding picks the side)
    CHECK(
        volume ==
        doctest::Approx(mass * V * V * erosion::finnie_angle_function(a) / (4 * p)).epsilon(1e-10));
    if (volume > best_volume) best_volume = volume, best = a_deg;
  }
  CHECK(best == 17); // the model's 16.85 degrees, to the sweep's 1 degree
}

TEST_CASE("the dry H-V bend: cell sums match the totals and the hotspot lies on the bend's "
          "outer half") {
  // 0.3 s of scenes/hv_bend_dry.toml: particles enter at 7 m/s, settle towards the bottom
  // of the horizontal leg (the outer side of the H-V bend) and are thrown onto the outer wall
  // where the bend turns them up, as in every dilute R/D = 1 bend.
  Simulation sim(test::scene("scenes/hv_bend_dry.toml", {"scene.duration=0.3"}));
  REQUIRE(sim.advance(std::uint64_t(std::llround(0.3 / 5e-6))));
  const WallWear& wear = sim.world().get<WallWear>();
  std::uint64_t impacts = 0, binned = 0;
  for (std::size_t c = 0; c < wear.impacts.size(); ++c)
    impacts += wear.impacts[c];
  for (std::uint64_t k : wear.angle_count)
    binned += k;
  REQUIRE(wear.total_impacts > 1000);
  CHECK(impacts == wear.total_impacts);
  CHECK(binned == wear.total_impacts);
  const auto j = wear_json(*sim.world().get<Walls>().pipe, sim.world().get<PipeWallCells>(), wear,
                           sim.world().get<WearSettings>(), 0.3);
  for (const char* model : {"finnie", "oka"}) {
    CAPTURE(model);
    const auto& hot = j[model]["hotspot"];
    REQUIRE(hot.is_object());
    CHECK(hot["piece"] == "bend");
    CHECK(std::abs(hot["around_from_outer_wall_deg"].get<double>()) < 90.0);
    CHECK(hot["depth_rate_m_s"].get<double>() > 0.0);
    // the one bend's own hotspot is the line's, and it holds most of the removed volume
    CHECK(j["bends"][0][std::string(model) + "_hotspot"]["cell"] == hot["cell"]);
    CHECK(j["bends"][0][std::string(model) + "_volume_share"].get<double>() > 0.5);
  }
}

TEST_CASE("wear of a two-bend line: each bend's own hotspot and share, the line's the hottest") {
  // A 0.5 m leg, a bend up, a 0.5 m rising leg, a bend to +x, a 0.5 m leg (R = 0.05 m). Made-up
  // removed volumes: a cell on each bend, bend 2's deeper per area, and one on the first leg.
  PipeSegmentSpec leg, up, over;
  leg.kind = PipeSegmentSpec::Kind::straight;
  leg.length = 0.5;
  up.kind = over.kind = PipeSegmentSpec::Kind::bend;
  up.bend_radius = over.bend_radius = 0.05;
  up.angle = over.angle = 0.5 * pi;
  up.turn = Vec3(0, 0, 1);
  over.turn = Vec3(1, 0, 0);
  const PipeSystem pipe =
      build_pipe(0.05, Vec3(0, 0, 0), Vec3(1, 0, 0), {leg, up, leg, over, leg}, 0);
  const PipeWallCells cells = pipe_wall_cells(pipe);
  WallWear wear;
  wear.resize(cells.cells());
  // the cell at arc length s, angle index j round the pipe
  const auto cell_at = [&](double s, std::size_t j) {
    std::size_t band = 0;
    while (cells.ring_s[band + 1] < s)
      ++band;
    return band * std::size_t(cells.around) + j;
  };
  const double bend_1 = 0.5 + 0.25 * 0.05 * 0.5 * pi,
               bend_2 = 1.0 + 0.05 * 0.5 * pi + 0.7 * 0.05 * 0.5 * pi;
  const std::size_t c1 = cell_at(bend_1, 3), c2 = cell_at(bend_2, 5), c0 = cell_at(0.2, 0);
  wear.finnie_volume[c1] = 1e-9 * cells.area[c1];
  wear.finnie_volume[c2] = 3e-9 * cells.area[c2];
  wear.finnie_volume[c0] = 0.5e-9 * cells.area[c0];
  WearSettings settings;
  settings.start = 0.0;
  const auto j = wear_json(pipe, cells, wear, settings, 1.0);
  REQUIRE(j["bends"].size() == 2);
  const auto& b1 = j["bends"][0]["finnie_hotspot"];
  const auto& b2 = j["bends"][1]["finnie_hotspot"];
  CHECK(b1["cell"] == c1);
  CHECK(b1["name"] == "bend 1");
  CHECK(b1["along_bend_deg"].get<double>() == doctest::Approx(22.5).epsilon(0.12)); // a 5 deg band
  CHECK(b2["cell"] == c2);
  CHECK(b2["name"] == "bend 2");
  CHECK(b2["depth_rate_m_s"].get<double>() == doctest::Approx(3e-9).epsilon(1e-12));
  CHECK(j["finnie"]["hotspot"]["cell"] == c2); // the line's hottest is bend 2's
  // each bend's share of the removed volume; the leg's cell is on neither
  const double total = wear.finnie_volume[c0] + wear.finnie_volume[c1] + wear.finnie_volume[c2];
  CHECK(j["bends"][0]["finnie_volume_share"].get<double>() ==
        doctest::Approx(wear.finnie_volume[c1] / total).epsilon(1e-12));
  CHECK(j["bends"][1]["finnie_volume_share"].get<double>() ==
        doctest::Approx(wear.finnie_volume[c2] / total).epsilon(1e-12));
  CHECK(j["bends"][0]["oka_hotspot"].is_null()); // Oka removed nothing
}
