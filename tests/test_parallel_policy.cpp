// SPDX-License-Identifier: MIT
// systems/parallel.hpp: below dem.serial_below a loop runs serially on the caller; above
// it the range is split into dem.parallel_grain chunks, each slot visited exactly once, and
// the policy's counters record the parallel loop (what the determinism tests rely on).
#include "systems/parallel.hpp"
#include <doctest/doctest.h>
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
