// SPDX-License-Identifier: MIT
// DEM benchmarks (issue: pipe/broadphase): ns per particle-step and the per-system
// profile at 1 and 2 threads, run side by side in one process, and the 2-thread speedup.
//   dry H-V bend: the scene is first run to t = 1 s (particles accumulate to ~5,000),
//                 then N steps are timed from that state;
//   dense box:    20,000 particles settling in a closed box, N steps.
// usage: bench_dem [--steps-bend N] [--steps-box N] [--rounds N] [--skip-bend] [--skip-box]
//                  [--reuse-fill] [--graph] [--set key=value]...
#include "engine/simulation.hpp"
#include "engine/snapshot_writer.hpp"
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <string>
#include <tbb/global_control.h>

using namespace elbow;

namespace {

struct Timing {
  double seconds = 0, particle_steps = 0;
  std::string profile;
  double ns_per_particle_step() const { return 1e9 * seconds / particle_steps; }
};

bool sequential_stages = true; // --graph: let independent nodes run concurrently

Timing time_steps(const std::string& scene, const std::vector<std::string>& set, int threads,
                  std::uint64_t steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  Simulation sim(Params::load(scene, set));
  sim.advance(1); // set-up and first step outside the timing
  Timing t;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < steps; ++k) {
    t.particle_steps += double(sim.world().get<ParticleState>().size());
    sim.advance(1, sequential_stages);
  }
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.profile = sim.profiler().table(t.seconds);
  const auto& list = sim.world().get<NeighbourList>();
  t.profile +=
      fmt::format("neighbour list: {} rebuilds, {} extensions by inserted particles, {} pairs\n",
                  list.builds, list.extensions, list.pairs());
  return t;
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

} // namespace

int main(int argc, char** argv) {
  std::uint64_t steps_bend = 4000, steps_box = 20000;
  std::vector<std::string> extra; // --set overrides for the timed runs
  bool bend = true, box = true, reuse_fill = false;
  int rounds_bend = 7, rounds_box = 3; // the bend's rounds are short (~1 s): take more
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--steps-bend" && a + 1 < argc)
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
      sequential_stages = false;
    else if (arg == "--set" && a + 1 < argc)
      extra.push_back(argv[++a]);
    else {
      fmt::print(stderr,
                 "usage: bench_dem [--steps-bend N] [--steps-box N] [--rounds N] "
                 "[--skip-bend] [--skip-box] [--reuse-fill] [--graph] [--set key=value]...\n");
      return 2;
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
        Simulation fill(Params::load(scene, {"output.snapshot_interval=0"}));
        RunOptions o;
        o.out_dir = fill_dir;
        o.progress = false;
        o.plots = false;
        const auto r = fill.run(o);
        fmt::print("dry H-V bend filled to t = {:g} s: {} particles ({:.1f} s)\n", r.simulated_time,
                   fill.world().get<ParticleState>().size(), r.wall_seconds);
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
