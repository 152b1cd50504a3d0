// SPDX-License-Identifier: MIT
// DEM benchmarks (issue: pipe/broadphase): ns per particle-step and the per-system
// profile at 1 and 2 threads, run side by side in one process, and the 2-thread speedup.
//   dry H-V bend: the scene is first run to t = 1 s (particles accumulate to ~5,000),
//                 then N steps are timed from that state;
//   dense box:    20,000 particles settling in a closed box, N steps.
// usage: bench_dem [--steps-bend N] [--steps-box N] [--rounds N] [--skip-bend] [--skip-box]
//                  [--reuse-fill] [--graph] [--set key=value]...
//
// Single-size mode (bench/growth.py): a dense box of N particles at T threads, one JSON
// line on stdout.
//   bench_dem --box N [--threads T] [--steps S] [--settle S0] [--spacing X] [--jitter J]
//             [--order morton|lattice] [--graph] [--set key=value]...
// The box side scales as 0.1 m (N / 20,000)^(1/3) (lid at twice the side), so every size
// has the same packing and fill height relative to the box. The lattice starts compressed
// (spacing X = 1.999 R, jitter J = 0.0004 R: every axis neighbour and the side walls
// overlap by ~1e-3 R, about what the weight of the column gives), stored in the engine's
// Z-order (what a long run has), S0 steps settle untimed, then S steps are timed.
#include "engine/io/snapshot_writer.hpp"
#include "engine/run/run_loop.hpp"
#include "engine/run/simulation.hpp"
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <toml++/toml.h>
#include <unistd.h>

using namespace elbow;

namespace {

struct Timing {
  double seconds = 0, particle_steps = 0;
  std::string profile;
  double ns_per_particle_step() const { return 1e9 * seconds / particle_steps; }
};

StageOrder stage_order = StageOrder::declared; // --graph: let independent nodes run concurrently

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Timing time_steps_here(const std::string& scene, const std::vector<std::string>& set,
                       std::uint64_t steps) {
  Simulation sim(Params::load(scene, set));
  sim.advance(1); // set-up and first step outside the timing
  Timing t;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < steps; ++k) {
    t.particle_steps += double(sim.world().get<ParticleState>().size());
    sim.advance(1, stage_order);
  }
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.profile = sim.profiler().table(t.seconds);
  const auto& list = sim.world().get<NeighbourList>();
  t.profile +=
      fmt::format("neighbour list: {} rebuilds, {} extensions by inserted particles, {} pairs\n",
                  list.builds, list.extensions, list.pairs());
  return t;
}

// Inside an arena of `threads` (a bare global_control leaks proxy tasks of the static
// partitioner: oneTBB #1403), as `elbow run` does.
Timing time_steps(const std::string& scene, const std::vector<std::string>& set, int threads,
                  std::uint64_t steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  tbb::task_arena arena(threads);
  return arena.execute([&] { return time_steps_here(scene, set, steps); });
}

// Rounds alternate 1 and 2 threads (a fresh simulation from the same state each time) and
// the best round of each counts: on a shared machine the minimum is the least disturbed
// figure, and alternating keeps a slow spell from favouring one side.
void compare(const std::string& name, const std::string& scene, const std::vector<std::string>& set,
             std::uint64_t steps, int rounds) {
  Timing best[2];
  for (int r = 0; r < rounds; ++r)
    for (int t = 0; t < 2; ++t) {
      Timing run = time_steps(scene, set, t + 1, steps);
      if (r == 0 || run.seconds < best[t].seconds) best[t] = std::move(run);
    }
  const Timing &one = best[0], &two = best[1];
  fmt::print("\n== {} (best of {} rounds) ==\n", name, rounds);
  fmt::print("1 thread : {:8.1f} ns per particle-step ({:.3g} particle-steps in {:.2f} s)\n",
             one.ns_per_particle_step(), one.particle_steps, one.seconds);
  fmt::print("{}", one.profile);
  fmt::print("2 threads: {:8.1f} ns per particle-step ({:.2f} s)\n", two.ns_per_particle_step(),
             two.seconds);
  fmt::print("{}", two.profile);
  fmt::print("2-thread speedup: {:.2f}x\n", one.seconds / two.seconds);
}

// --- single-size dense box (--box N) ---

struct BoxOptions {
  std::uint64_t particles = 0;
  int threads = 1;
  std::uint64_t steps = 0;  // 0: ~1e8 particle-steps
  std::uint64_t settle = 0; // untimed steps before the timing (at least the first step)
  double spacing = 1.999, jitter = 0.0004; // lattice, in radii
  // Storage order of the particles: "morton" is the engine's reorder (a long run's order;
  // the first reorder comes at step dem.reorder_interval = 2,000), "lattice" row by row.
  std::string order = "morton";
  std::vector<std::string> set;
};

// The box: rows of `per_row` particles spanning it from wall to wall (the first and last
// centres spacing / 2 from the walls, like mirror images: the walls touch too), about
// 0.1 m (N / 20,000)^(1/3) wide; the lid at twice the side.
struct BoxGeometry {
  int per_row = 0;
  double side = 0;
};
BoxGeometry box_geometry(const BoxOptions& o) {
  constexpr double radius = 0.0015; // make_dense_box.py
  const double spacing = o.spacing * radius;
  const double nominal = 0.1 * std::cbrt(double(o.particles) / 20000.0);
  BoxGeometry b;
  b.per_row = std::max(1, int(std::lround(nominal / spacing)));
  b.side = b.per_row * spacing;
  return b;
}

// Writes the box scene (bench/dense_box.toml with the walls moved out to the side) and its
// particles into `dir`; returns the scene path.
std::string write_box_scene(const std::filesystem::path& dir, const BoxOptions& o,
                            const BoxGeometry& box) {
  const std::string src = ELBOW_SOURCE_DIR;
  const std::string csv = (dir / "particles.csv").string();
  const std::string cmd = fmt::format(
      "/usr/bin/python3 '{}/bench/make_dense_box.py' '{}' {} --side {:.17g} --spacing {:.17g} "
      "--jitter {:.17g} --margin {:.17g} --per-row {} --order {}",
      src, csv, o.particles, box.side, o.spacing, o.jitter, 0.5 * o.spacing, box.per_row, o.order);
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("generator failed: " + cmd);
  toml::table scene = toml::parse_file(src + "/bench/dense_box.toml");
  toml::table& info = *scene["scene"].as_table();
  info.insert_or_assign("name", fmt::format("dense_box_{}", o.particles));
  info.insert_or_assign("duration", 1e9); // advanced step by step: never reached
  scene.insert_or_assign("particles", toml::table{{"file", csv}});
  // The far walls (lid, x1, y1) pass through (side, side, 2 side).
  const double side = box.side;
  scene["wall"].as_array()->for_each([&](toml::table& wall) {
    const toml::array& p = *wall["point"].as_array();
    if (p[0].value_or(0.0) != 0.0)
      wall.insert_or_assign("point", toml::array{side, side, 2 * side});
  });
  const std::string path = (dir / "dense_box.toml").string();
  std::ofstream(path) << scene << "\n";
  return path;
}

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double broadphase_seconds(const Profiler& profiler) {
  for (const ProfileEntry& e : profiler.entries())
    if (e.name == "broadphase") return e.seconds;
  return 0.0;
}

// Highest particle top, m.
double fill_height(const World& world) {
  const ParticleState& s = world.get<ParticleState>();
  const ParticleProperties& props = world.get<ParticleProperties>();
  double top = 0;
  for (std::size_t p = 0; p < s.size(); ++p)
    top = std::max(top, s.position.z[p] + props.radius[p]);
  return top;
}

// Mean over the particles of the touching pair partners, and of the touching walls.
struct ContactCounts {
  double pair = 0, wall = 0;
};
ContactCounts contact_counts(const World& world) {
  const double n = double(world.get<ParticleState>().size());
  const WallContacts& walls = world.get<WallContacts>();
  std::size_t touching_walls = 0;
  for (const std::int16_t w : walls.wall)
    touching_walls += w >= 0;
  return {double(world.get<NeighbourList>().touching_entries) / n, double(touching_walls) / n};
}

int run_box(const BoxOptions& o) {
  const BoxGeometry box = box_geometry(o);
  const std::uint64_t steps =
      o.steps ? o.steps : std::max<std::uint64_t>(20, std::uint64_t(1e8 / double(o.particles)));
  const auto dir = std::filesystem::temp_directory_path() /
                   fmt::format("elbow_bench_box_{}_{}", o.particles, ::getpid());
  std::filesystem::create_directories(dir);
  struct Cleanup { // the particle file of 1e6 particles is 50 MB
    std::filesystem::path dir;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup{dir};
  nlohmann::json out;
  const auto t_setup = std::chrono::steady_clock::now();
  const std::string scene = write_box_scene(dir, o, box);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(o.threads));
  // The whole run inside an arena of T threads (a bare global_control leaks proxy tasks of
  // the static partitioner: oneTBB #1403, as in engine/app/main.cpp).
  tbb::task_arena arena(o.threads);
  arena.execute([&] {
    Simulation sim(Params::load(scene, o.set));
    const double setup_s = seconds_since(t_setup);
    const std::size_t n = sim.world().get<ParticleState>().size();
    const auto t_settle = std::chrono::steady_clock::now();
    // set-up and settling
    if (!sim.advance(std::max<std::uint64_t>(1, o.settle), stage_order))
      throw std::runtime_error("the simulation stopped while settling");
    const double settle_s = seconds_since(t_settle);
    const ContactCounts c0 = contact_counts(sim.world());
    const NeighbourList& list = sim.world().get<NeighbourList>();
    const std::uint64_t builds0 = list.builds;
    const std::vector<ProfileEntry> before = sim.profiler().entries();
    double particle_steps = 0;
    const double cpu0 = process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; k < steps; ++k) {
      particle_steps += double(sim.world().get<ParticleState>().size());
      if (!sim.advance(1, stage_order)) throw std::runtime_error("the simulation stopped");
    }
    const double seconds = seconds_since(t0);
    const double cpu = process_cpu_seconds() - cpu0;
    const ContactCounts c1 = contact_counts(sim.world());
    double speed = 0;
    const Vec3Array& v = sim.world().get<ParticleState>().velocity;
    for (std::size_t p = 0; p < v.size(); ++p)
      speed += std::sqrt(v.x[p] * v.x[p] + v.y[p] * v.y[p] + v.z[p] * v.z[p]);
    std::vector<ProfileEntry> profile = sim.profiler().entries();
    for (std::size_t k = 0; k < profile.size(); ++k)
      if (k < before.size()) {
        profile[k].seconds -= before[k].seconds;
        profile[k].calls -= before[k].calls;
      }
    std::stable_sort(profile.begin(), profile.end(),
                     [](const auto& a, const auto& b) { return a.seconds > b.seconds; });
    nlohmann::json systems = nlohmann::json::array();
    for (const ProfileEntry& e : profile)
      systems.push_back({{"system", e.name},
                         {"seconds", e.seconds},
                         {"calls", e.calls},
                         {"share", e.seconds / seconds},
                         {"ns_per_particle_step", 1e9 * e.seconds / particle_steps}});
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double rss_timed = double(usage.ru_maxrss) / 1024.0;
    const std::uint64_t builds1 = list.builds, touching = list.touching_entries / 2,
                        listed = list.pairs();
    // One neighbour-list rebuild after the timing, for the peak memory: a packing at rest
    // rebuilds rarely (the timed steps may have none), and a rebuild holds a copy of the
    // contact history besides both lists. Moving particle 0's reference position past its
    // allowance triggers it, as a moving particle would.
    NeighbourList& mutable_list = sim.world().get<NeighbourList>();
    mutable_list.reference_position.x[0] += 1.0;
    const double broadphase_before = broadphase_seconds(sim.profiler());
    if (!sim.advance(1, stage_order)) throw std::runtime_error("the simulation stopped");
    const double rebuild_s = broadphase_seconds(sim.profiler()) - broadphase_before;
    if (list.builds != builds1 + 1) throw std::runtime_error("the forced rebuild did not happen");
    getrusage(RUSAGE_SELF, &usage);
    out = {{"mode", "box"},
           {"particles", n},
           {"threads", o.threads},
           {"steps", steps},
           {"settle_steps", std::max<std::uint64_t>(1, o.settle)},
           {"side_m", box.side},
           {"per_row", box.per_row},
           {"fill_height_m", fill_height(sim.world())},
           {"lattice_spacing_radii", o.spacing},
           {"lattice_jitter_radii", o.jitter},
           {"order", o.order},
           {"seconds", seconds},
           {"ns_per_particle_step", 1e9 * seconds / particle_steps},
           // process CPU time / wall time of the timed steps: the cores the run really had
           // on a shared machine
           {"cores_used", cpu / seconds},
           {"setup_seconds", setup_s},
           {"settle_seconds", settle_s},
           // touching pair partners and touching walls per particle, before and after the
           // timed steps (a pair counts at both of its particles)
           {"pair_contacts_per_particle", c1.pair},
           {"wall_contacts_per_particle", c1.wall},
           {"contacts_per_particle", c1.pair + c1.wall},
           {"pair_contacts_per_particle_start", c0.pair},
           {"wall_contacts_per_particle_start", c0.wall},
           {"touching_pairs", touching},
           {"neighbour_pairs", listed},
           {"neighbour_rebuilds", builds1 - builds0}, // in the timed steps
           {"neighbour_rebuilds_total", builds1},     // from the start, the first build included
           {"mean_speed_m_s", n ? speed / double(n) : 0.0},
           // broadphase time of the forced rebuild
           {"rebuild_ns_per_particle", 1e9 * rebuild_s / double(n)},
           {"max_rss_mib_timed", rss_timed},
           {"max_rss_mib", double(usage.ru_maxrss) / 1024.0},
           {"profile", systems}};
  });
  fmt::print("{}\n", out.dump());
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  std::uint64_t steps_bend = 4000, steps_box = 20000;
  std::vector<std::string> extra; // --set overrides for the timed runs
  bool bend = true, box = true, reuse_fill = false;
  int rounds_bend = 7, rounds_box = 3; // the bend's rounds are short (~1 s): take more
  BoxOptions single;                   // --box N: one size, one thread count
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--box" && a + 1 < argc)
      single.particles = std::stoull(argv[++a]);
    else if (arg == "--threads" && a + 1 < argc)
      single.threads = std::max(1, std::stoi(argv[++a]));
    else if (arg == "--steps" && a + 1 < argc)
      single.steps = std::stoull(argv[++a]);
    else if (arg == "--settle" && a + 1 < argc)
      single.settle = std::stoull(argv[++a]);
    else if (arg == "--spacing" && a + 1 < argc)
      single.spacing = std::stod(argv[++a]);
    else if (arg == "--jitter" && a + 1 < argc)
      single.jitter = std::stod(argv[++a]);
    else if (arg == "--order" && a + 1 < argc)
      single.order = argv[++a];
    else if (arg == "--steps-bend" && a + 1 < argc)
      steps_bend = std::stoull(argv[++a]);
    else if (arg == "--steps-box" && a + 1 < argc)
      steps_box = std::stoull(argv[++a]);
    else if (arg == "--rounds" && a + 1 < argc)
      rounds_bend = rounds_box = std::max(1, std::stoi(argv[++a]));
    else if (arg == "--skip-bend")
      bend = false;
    else if (arg == "--skip-box")
      box = false;
    else if (arg == "--reuse-fill")
      reuse_fill = true;
    else if (arg == "--graph")
      stage_order = StageOrder::graph;
    else if (arg == "--set" && a + 1 < argc)
      extra.push_back(argv[++a]);
    else {
      fmt::print(stderr,
                 "usage: bench_dem [--steps-bend N] [--steps-box N] [--rounds N] "
                 "[--skip-bend] [--skip-box] [--reuse-fill] [--graph] [--set key=value]...\n"
                 "       bench_dem --box N [--threads T] [--steps S] [--settle S0] "
                 "[--spacing X] [--jitter J] [--order morton|lattice] [--graph] "
                 "[--set key=value]...\n");
      return 2;
    }
  }
  if (single.particles > 0) {
    single.set = extra;
    try {
      return run_box(single);
    } catch (const std::exception& e) {
      fmt::print(stderr, "bench_dem: {}\n", e.what());
      return 1;
    }
  }
  const std::string src = ELBOW_SOURCE_DIR;
  const auto work = std::filesystem::temp_directory_path() / "elbow_bench_dem";
  std::filesystem::create_directories(work);
  try {
    if (bend) {
      // Fill the pipe: run the dry H-V scene to 1 s once (2 threads), keep its last snapshot.
      const std::string scene = src + "/scenes/hv_bend_dry.toml";
      const std::string fill_dir = (work / "hv_fill").string();
      if (!(reuse_fill && std::filesystem::exists(fill_dir + "/particles.h5"))) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        tbb::task_arena arena(2); // oneTBB #1403, as in time_steps
        arena.execute([&] {
          Simulation fill(Params::load(scene, {"output.snapshot_interval=0"}));
          RunOptions o;
          o.out_dir = fill_dir;
          o.progress = false;
          o.plots = false;
          const auto r = run(fill, o);
          fmt::print("dry H-V bend filled to t = {:g} s: {} particles ({:.1f} s)\n",
                     r.simulated_time, fill.world().get<ParticleState>().size(), r.wall_seconds);
        });
      }
      // Start from that state (contact history restarts from zero), inlet still on.
      std::vector<std::string> set = {"particles.file=\"" + fill_dir + "/particles.h5\"",
                                      "scene.duration=10"};
      set.insert(set.end(), extra.begin(), extra.end());
      compare("dry H-V bend", scene, set, steps_bend, rounds_bend);
    }
    if (box) {
      const std::string csv = (work / "dense_box.csv").string();
      const std::string cmd =
          fmt::format("/usr/bin/python3 '{}/bench/make_dense_box.py' '{}' 20000", src, csv);
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("generator failed: " + cmd);
      std::filesystem::copy_file(src + "/bench/dense_box.toml", work / "dense_box.toml",
                                 std::filesystem::copy_options::overwrite_existing);
      const std::string scene = (work / "dense_box.toml").string();
      std::vector<std::string> set = {"scene.duration=10"};
      set.insert(set.end(), extra.begin(), extra.end());
      compare("dense box, 20,000 particles", scene, set, steps_box, rounds_box);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench_dem: {}\n", e.what());
    return 1;
  }
  return 0;
}
