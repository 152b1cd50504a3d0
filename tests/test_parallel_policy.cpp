// SPDX-License-Identifier: MIT
// systems/parallel.hpp: below dem.serial_below a loop runs serially on the caller; above
// it the range is split into dem.parallel_grain chunks, each slot visited exactly once, and
// the policy's counters record the parallel loop (what the determinism tests rely on).
// systems/flag_scan.hpp: the screens' scan visits exactly the set flags, in order.
#include "systems/flag_scan.hpp"
#include "systems/parallel.hpp"
#include <doctest/doctest.h>
#include <random>
#include <tbb/global_control.h>
#include <vector>

using namespace elbow;

TEST_CASE("particle loops: serial below the threshold, split into grains above it") {
  tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  ParallelPolicy policy;
  policy.serial_below = 1000;
  policy.grain = 10;
  std::vector<int> visits(999, 0);
  std::size_t calls = 0;
  for_each_range(policy, visits.size(), [&](std::size_t b, std::size_t e) {
    ++calls; // serial: one call over everything, on this thread
    for (std::size_t i = b; i < e; ++i)
      ++visits[i];
  });
  CHECK(calls == 1);
  CHECK(policy.parallel_loops == 0);
  policy.serial_below = 0;
  for_each_slot(policy, visits.size(), [&](std::size_t i) { ++visits[i]; }); // own slots only
  for (int v : visits)
    REQUIRE(v == 2);
  CHECK(policy.parallel_loops == 1);
  CHECK(reduce_grain(policy, 999) == 10);
  policy.serial_below = 5000;
  CHECK(reduce_grain(policy, 999) == 5000); // one range: serial
}

TEST_CASE("flag scan: exactly the set flags of any range, in increasing order") {
  // Sparse and dense flags, ranges that start and end inside a word of eight, empty ones:
  // the word-at-a-time skip must neither lose nor repeat a flag.
  std::mt19937 rng(7);
  for (const double density : {0.0, 0.003, 0.2, 1.0}) {
    std::vector<unsigned char> flags(1000);
    std::bernoulli_distribution set(density);
    for (unsigned char& f : flags)
      f = set(rng) ? static_cast<unsigned char>(1 + rng() % 255) : 0;
    for (const auto& [begin, end] : {std::pair<std::size_t, std::size_t>{0, 1000},
                                     {3, 997},
                                     {5, 12},
                                     {8, 16},
                                     {7, 7},
                                     {999, 1000}}) {
      std::vector<std::size_t> seen, expected;
      for_each_flagged(flags.data(), begin, end, [&](std::size_t i) { seen.push_back(i); });
      for (std::size_t i = begin; i < end; ++i)
        if (flags[i]) expected.push_back(i);
      CHECK(seen == expected);
    }
  }
}
