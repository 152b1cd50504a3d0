// SPDX-License-Identifier: MIT
// 1 and 2 threads give bitwise-identical snapshots and summary metrics (no floating-
// point atomics; per-contact forces gathered per particle in a fixed order).
#include "tests/support.hpp"
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

using namespace elbow;

TEST_CASE("1 and 2 threads give bitwise-identical outputs on a colliding box of particles") {
  // 1,728 particles (above the parallel grain, so the parallel paths run) on a jittered
  // lattice with random velocities in a closed box: many pair and wall contacts.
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
    const auto r = test::run_elbow(
        fmt::format("run '{0}/box.toml' --quiet --threads {1} --out '{0}/t{1}'", dir, threads));
    REQUIRE_MESSAGE(r.exit_code == 0, r.output);
  }
  // The concurrent flow-graph schedule must give the same bytes as the ordered one.
  const auto g = test::run_elbow(
      fmt::format("run '{0}/box.toml' --quiet --threads 2 --schedule graph --out '{0}/g2'", dir));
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
}
