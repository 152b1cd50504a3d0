// SPDX-License-Identifier: MIT
// 1 and 2 threads give bitwise-identical snapshots and summary metrics (no floating-
// point atomics; per-contact forces gathered per particle in a fixed order). The scenes
// are smaller than dem.serial_below's default (8,192), so the tests lower it to 0: every
// particle loop takes the parallel path, and the summary's counters show that at 2
// threads chunks really ran on a second thread.
#include "engine/run/simulation.hpp"
#include "tests/support.hpp"
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

using namespace elbow;

TEST_CASE("1 and 2 threads give bitwise-identical outputs on a colliding box of particles") {
  // 1,728 particles on a jittered lattice with random velocities in a closed box: many pair
  // and wall contacts.
  const std::string dir = test::temp_dir("det");
  {
    std::ofstream csv(dir + "/particles.csv");
    csv << "x,y,z,vx,vy,vz,radius\n";
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3), vel(-1.0, 1.0);
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j)
        for (int k = 0; k < 12; ++k)
          csv << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},0.0015\n",
                             0.002 + 0.0032 * i + jitter(rng), 0.002 + 0.0032 * j + jitter(rng),
                             0.002 + 0.0032 * k + jitter(rng), vel(rng), vel(rng), vel(rng));
  }
  std::ofstream(dir + "/box.toml") << R"([scene]
duration = 2e-3
[dem]
dt = 5e-6
[particles]
file = "particles.csv"
[output]
snapshot_interval = 1e-3
[[wall]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
[[wall]]
point = [0.04, 0.04, 0.04]
normal = [0.0, 0.0, -1.0]
[[wall]]
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
[[wall]]
point = [0.04, 0.04, 0.04]
normal = [-1.0, 0.0, 0.0]
[[wall]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
[[wall]]
point = [0.04, 0.04, 0.04]
normal = [0.0, -1.0, 0.0]
)";
  for (int threads : {1, 2}) {
    const auto r =
        test::run_elbow(fmt::format("run '{0}/box.toml' --quiet --threads {1} --out '{0}/t{1}' "
                                    "--set dem.serial_below=0 --set dem.parallel_grain=128",
                                    dir, threads));
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  }
  // The concurrent flow-graph schedule must give the same bytes as the ordered one.
  const auto g = test::run_elbow(
      fmt::format("run '{0}/box.toml' --quiet --threads 2 --schedule "
                  "graph --out '{0}/g2' --set dem.serial_below=0 --set dem.parallel_grain=128",
                  dir));
  REQUIRE_MESSAGE(g.exit_code == 0, g.output);
  const std::string h5_1 = test::read_file(dir + "/t1/particles.h5");
  const std::string h5_2 = test::read_file(dir + "/t2/particles.h5");
  REQUIRE(h5_1.size() > 100000);
  CHECK(h5_1 == h5_2);
  CHECK(test::read_file(dir + "/g2/particles.h5") == h5_2);
  const auto s1 = nlohmann::json::parse(test::read_file(dir + "/t1/summary.json"));
  const auto s2 = nlohmann::json::parse(test::read_file(dir + "/t2/summary.json"));
  CHECK(s1["metrics"] == s2["metrics"]);
  CHECK(s1["particles"] == s2["particles"]);
  CHECK(s1["stability"] == s2["stability"]);
  CHECK(s1["threads"] == 1);
  CHECK(s2["threads"] == 2);
  // The parallel path ran (every step: kick, drift, contacts, guard), and at 2 threads a
  // second thread did part of the work (how much depends on the machine's load: > 0).
  CHECK(s1["parallel_loops"].get<int>() >= 400);
  CHECK(s2["parallel_loops"] == s1["parallel_loops"]);
  CHECK(s1["parallel_chunks_on_helper_threads"] == 0);
  CHECK(s2["parallel_chunks_on_helper_threads"].get<int>() > 0);
}

TEST_CASE("the parallel path at 1 and 2 threads, ordered and as a graph with branches, on a pipe "
          "with an inlet") {
  // The inlet pipe with a probe: particles inserted at random, removed at the outlet and
  // reordered, so the population changes every step. Its DEM step graph branches three
  // ways after the drift (probe sampling, wall contacts, broadphase -> pair contacts) and
  // joins at the second kick, so the flow-graph schedule really runs nodes concurrently.
  const std::string dir = test::temp_dir("det_pipe");
  const std::string scene = dir + "/pipe.toml";
  std::ofstream(scene) << test::read_file(test::source_path("tests/scenes/pipe_inlet.toml"))
                       << "\n[[probe]]\nstation = 1.0\nbins = 8\n";
  {
    Simulation sim(Params::load(scene, {}));
    const auto& deps = sim.step_stage().dependencies();
    std::size_t branches = 0, joins = 0;
    for (std::size_t k = 0; k < deps.size(); ++k) {
      joins += deps[k].size() >= 2;
      for (std::size_t j = 0; j < deps.size(); ++j)
        branches += deps[j].size() == 1 && deps[j][0] == k;
    }
    CHECK(joins >= 1);
    CHECK(branches >= 4); // 3 after the drift, and more in the chain after the join
  }
  const std::string set =
      "--set scene.duration=0.07 --set inlet.mass_flux=40 --set dem.reorder_interval=100 "
      "--set dem.serial_below=0 --set dem.parallel_grain=64 --set output.snapshot_interval=0.01";
  const std::pair<const char*, const char*> runs[] = {
      {"t1", "--threads 1"}, {"t2", "--threads 2"}, {"g2", "--threads 2 --schedule graph"}};
  for (const auto& [name, flags] : runs) {
    const auto r = test::run_elbow(
        fmt::format("run '{}' --quiet {} --out '{}/{}' {}", scene, flags, dir, name, set));
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  }
  const std::string h5_1 = test::read_file(dir + "/t1/particles.h5");
  REQUIRE(h5_1.size() > 100000);
  const auto s1 = nlohmann::json::parse(test::read_file(dir + "/t1/summary.json"));
  CHECK(s1["probes"][0]["crossings"].get<int>() > 0);
  CHECK(s1["particles"]["final"].get<int>() > 300);
  CHECK(s1["parallel_chunks_on_helper_threads"] == 0);
  for (const char* other : {"t2", "g2"}) {
    CAPTURE(other);
    CHECK(test::read_file(fmt::format("{}/{}/particles.h5", dir, other)) == h5_1);
    CHECK(test::read_file(fmt::format("{}/{}/probe_xD1.csv", dir, other)) ==
          test::read_file(dir + "/t1/probe_xD1.csv"));
    const auto s =
        nlohmann::json::parse(test::read_file(fmt::format("{}/{}/summary.json", dir, other)));
    CHECK(s["particles"] == s1["particles"]);
    CHECK(s["stability"] == s1["stability"]);
    CHECK(s["parallel_loops"].get<int>() > 1000);
    CHECK(s["parallel_chunks_on_helper_threads"].get<int>() > 0);
  }
}
