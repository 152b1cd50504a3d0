// SPDX-License-Identifier: MIT
#include "engine/app/studies.hpp"
#include "engine/io/data_files.hpp"
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include "engine/run/summary.hpp"
#include "engine/scene/params.hpp"
#include "engine/scene/scene_params.hpp"
#include "engine/scene/timestep_check.hpp"
#include "systems/hertz_mindlin.hpp"
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <tbb/parallel_for.h>

namespace elbow {
namespace {

// Particle-wall timescales of the scene's particle 0 for shear modulus G (both materials).
struct Timescales {
  double sqrt_m_over_k, collision_time, gap;
};

Timescales timescales(const Params& p, double speed) {
  const SceneParams sp = typed_parameters(p);
  Material particle, wall;
  particle.density = sp.particle_material.density;
  particle.shear_modulus = sp.particle_material.shear_modulus;
  particle.poisson = sp.particle_material.poisson;
  wall.shear_modulus = sp.wall_material.shear_modulus;
  wall.poisson = sp.wall_material.poisson;
  if (sp.particle.empty())
    p.fail("particle", "the study follows [[particle]] 0: the scene has none");
  const double radius = sp.particle[0].radius;
  const double mass = particle.density * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
  PairConstants pc = mix_materials(particle, wall);
  pc.model = contact_model_named(sp.dem.contact_model);
  pc.characteristic_speed = speed; // the study's impact speed, as the engine's check.impact_speed
  const LawScales law = law_scales(pc, mass, radius, speed);
  return {std::sqrt(mass / law.stiffness), law.collision_time, 0.0};
}

double distance_to_nearest_wall(const Params& p) {
  const SceneParams sp = typed_parameters(p);
  if (sp.particle.empty())
    p.fail("particle", "the study follows [[particle]] 0: the scene has none");
  const Vec3 x = sp.particle[0].position;
  double d = 1e300;
  for (const WallEntry& w : sp.wall) {
    const Vec3 n = w.normal.normalized();
    d = std::min(d, std::abs((x - w.point).dot(n)));
  }
  return d - sp.particle[0].radius;
}

// Runs a study case to its end: one thread (the cases run side by side), no progress, no
// files.
void run_case(Simulation& sim) {
  RunOptions quiet;
  quiet.threads = 1;
  quiet.progress = false;
  run(sim, quiet);
}

std::string g_str(double v) {
  return fmt::format("{:.6g}", v);
}

} // namespace

bool plot_study(const std::string& kind, const std::string& csv, const std::string& png) {
  const auto script = data_file_or_note("scripts/plot_study.py", "plot");
  if (!script) return false;
  const std::string cmd =
      fmt::format("/usr/bin/python3 '{}' {} '{}' '{}'", *script, kind, csv, png);
  if (std::system(cmd.c_str()) != 0) {
    fmt::print(stderr, "note: plot not written ({} failed; is python3-matplotlib installed?)\n",
               cmd);
    return false;
  }
  return true;
}

std::vector<OverlapCase> run_overlap_study(const OverlapStudyOptions& o) {
  std::vector<OverlapCase> cases;
  for (double v : o.speeds)
    for (double g : o.shear_moduli)
      cases.push_back({g, v, 0, false, 0});
  // Validate once up front so a bad scene fails before any work.
  Params::load(o.scene, {});
  tbb::parallel_for(std::size_t(0), cases.size(), [&](std::size_t k) {
    OverlapCase& c = cases[k];
    std::vector<std::string> set = {
        "material.particle.shear_modulus=" + g_str(c.shear_modulus),
        "material.wall.shear_modulus=" + g_str(c.shear_modulus),
        fmt::format("particle[0].velocity=[0.0, 0.0, {}]", g_str(-c.speed)), "output.monitor=true",
        "dem.allow_unstable=true"}; // the soft cases pass through the wall: that is the result
    const Params base = Params::load(o.scene, set);
    const Timescales ts = timescales(base, c.speed);
    // 0.02 sqrt(m/k_n) resolves even the softest impacts with > 100 steps; run until the
    // particle is well clear of the wall again (or has passed through).
    const double dt = 0.02 * ts.sqrt_m_over_k;
    const double duration = distance_to_nearest_wall(base) / c.speed + 3.0 * ts.collision_time;
    set.push_back("dem.dt=" + g_str(dt));
    set.push_back("scene.duration=" + g_str(duration));
    Simulation sim(Params::load(o.scene, set));
    run_case(sim);
    const auto m = scene_metrics(sim.world());
    c.passed_through = sim.world().get<Diagnostics>().escapes > 0;
    c.max_overlap_percent = m.value("max_overlap_percent_of_diameter", 0.0);
    if (m.contains("first_collision") && m["first_collision"]["restitution"].is_number())
      c.restitution = m["first_collision"]["restitution"].get<double>();
  });
  if (!o.out_dir.empty()) {
    std::filesystem::create_directories(o.out_dir);
    const std::string csv = o.out_dir + "/overlap.csv";
    {
      std::ofstream f(csv + ".part");
      f << "shear_modulus_Pa,impact_speed_m_s,max_overlap_percent_diameter,passed_through,"
           "restitution\n";
      for (const auto& c : cases)
        f << fmt::format("{:.6g},{:g},{:.6g},{},{:.6g}\n", c.shear_modulus, c.speed,
                         c.max_overlap_percent, c.passed_through ? 1 : 0, c.restitution);
    }
    std::filesystem::rename(csv + ".part", csv);
    if (o.plot) plot_study("overlap", csv, o.out_dir + "/overlap.png");
  }
  return cases;
}

std::string overlap_table(const std::vector<OverlapCase>& cases) {
  std::vector<double> speeds;
  for (const auto& c : cases)
    if (std::find(speeds.begin(), speeds.end(), c.speed) == speeds.end()) speeds.push_back(c.speed);
  std::string out = fmt::format("{:>10}", "G [Pa]");
  for (double v : speeds)
    out += fmt::format(" {:>16}", fmt::format("{:g} m/s", v));
  out += "\n";
  for (const auto& row : cases) {
    if (row.speed != speeds.front()) continue;
    out += fmt::format("{:>10.3g}", row.shear_modulus);
    for (double v : speeds)
      for (const auto& c : cases)
        if (c.speed == v && c.shear_modulus == row.shear_modulus)
          out += c.passed_through ? fmt::format(" {:>16}", "passes through")
                                  : fmt::format(" {:>15.3f}%", c.max_overlap_percent);
    out += "\n";
  }
  return out;
}

TimestepStudyResult run_timestep_study(const TimestepStudyOptions& o) {
  TimestepStudyResult r;
  for (double g : o.shear_moduli)
    for (double c : o.fractions)
      r.cases.push_back({g, c, 0, {}, 0, 0, false});
  Params::load(o.scene, {});
  tbb::parallel_for(std::size_t(0), r.cases.size(), [&](std::size_t k) {
    TimestepCase& c = r.cases[k];
    std::vector<std::string> set = {"material.particle.shear_modulus=" + g_str(c.shear_modulus),
                                    "material.wall.shear_modulus=" + g_str(c.shear_modulus),
                                    "output.monitor=true",
                                    "dem.allow_unstable=true"}; // the sweep goes past C = 2
    const Params base = Params::load(o.scene, set);
    const double v0 = base.vec3("particle[0].velocity").norm();
    const Timescales ts = timescales(base, v0);
    c.dt = c.fraction * ts.sqrt_m_over_k;
    // Each collision: free flight across the gap plus the contact. 2 % margin.
    const double gap = 2.0 * distance_to_nearest_wall(base);
    const double duration = 1.02 * o.collisions * (gap / v0 + ts.collision_time);
    set.push_back(fmt::format("dem.dt={:.17g}", c.dt));
    set.push_back("scene.duration=" + g_str(duration));
    Simulation sim(Params::load(o.scene, set));
    run_case(sim);
    const auto& monitor = sim.world().get<ImpactMonitor>();
    c.collisions = monitor.collisions.size();
    c.escaped = sim.world().get<Diagnostics>().escapes > 0;
    double worst = 0;
    for (std::size_t s = 0; s < monitor.crossing_speeds.size(); ++s) {
      if (s >= std::size_t(o.collisions)) break;
      const double e = 100.0 * std::abs(monitor.crossing_speeds[s] - v0) / v0;
      worst = std::max(worst, e);
      c.errors_percent.push_back(e);
    }
    c.max_error_percent = c.escaped ? 1e300 : worst;
  });
  for (double g : o.shear_moduli) {
    double accepted = 0, dt = 0;
    for (const auto& c : r.cases) // fractions ascending within each G
      if (c.shear_modulus == g) {
        if (c.max_error_percent >= o.tolerance_percent) break;
        accepted = c.fraction;
        dt = c.dt;
      }
    r.accepted_fraction.push_back({g, accepted});
    r.accepted_dt.push_back(dt);
  }
  if (!o.out_dir.empty()) {
    std::filesystem::create_directories(o.out_dir);
    const std::string csv = o.out_dir + "/timestep.csv";
    {
      std::ofstream f(csv + ".part");
      f << "shear_modulus_Pa,C,dt_s,collision,error_percent\n";
      for (const auto& c : r.cases)
        for (std::size_t s = 0; s < c.errors_percent.size(); ++s)
          f << fmt::format("{:.6g},{:g},{:.6g},{},{:.6g}\n", c.shear_modulus, c.fraction, c.dt,
                           s + 1, c.errors_percent[s]);
    }
    std::filesystem::rename(csv + ".part", csv);
    if (o.plot) plot_study("timestep", csv, o.out_dir + "/timestep.png");
  }
  return r;
}

std::string timestep_table(const TimestepStudyResult& r, const TimestepStudyOptions& o) {
  std::string out = fmt::format("{:>10} {:>6} {:>12} {:>11} {:>16}\n", "G [Pa]", "C", "dt [s]",
                                "collisions", "max error [%]");
  for (const auto& c : r.cases)
    out += fmt::format("{:>10.3g} {:>6.3g} {:>12.4g} {:>11} {:>16}\n", c.shear_modulus, c.fraction,
                       c.dt, c.collisions,
                       c.escaped ? std::string("passes through")
                                 : fmt::format("{:.5f}", c.max_error_percent));
  out += fmt::format("\nlargest acceptable C (error < {:g} % for it and every smaller C):\n",
                     o.tolerance_percent);
  for (std::size_t k = 0; k < r.accepted_fraction.size(); ++k) {
    const double g = r.accepted_fraction[k].first;
    std::string paper;
    if (std::abs(g - 1e9) < 1) paper = "   paper: C = 1   -> dt = 6.65e-07 s";
    if (std::abs(g - 1e7) < 1) paper = "   paper: C = 0.9 -> dt = 5.98e-06 s";
    out += fmt::format("  G = {:.3g} Pa: C = {:g} -> dt = {:.3g} s{}\n", g,
                       r.accepted_fraction[k].second, r.accepted_dt[k], paper);
  }
  return out;
}

} // namespace elbow
