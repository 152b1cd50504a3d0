// SPDX-License-Identifier: MIT
// systems/work_team.hpp: the spinning team of the DEM sub-steps. Every slot of a loop is
// visited exactly once whether or not a helper serves, the helper takes chunks from the
// back, a loop posted while another holds the team is refused (its caller runs it alone),
// the body's exceptions reach the owner, and the team's loops give the same bytes as serial
// ones through for_each_range and reduce_range.
#include "systems/parallel.hpp"
#include "systems/work_team.hpp"
#include <atomic>
#include <chrono>
#include <doctest/doctest.h>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace elbow;

namespace {

// A helper thread serving `team` for the lifetime of the object, started before any loop
// and waited for until it serves (so the loops below really have a helper).
struct Helper {
  WorkTeam& team;
  std::atomic<bool> stop{false};
  std::thread thread;
  explicit Helper(WorkTeam& t) : team(t), thread([this] { team.serve(stop); }) {
    while (!team.has_helpers())
      std::this_thread::yield();
  }
  ~Helper() {
    stop.store(true);
    thread.join();
  }
};

} // namespace

TEST_CASE("work team: alone, every slot once in one call") {
  WorkTeam team;
  std::vector<int> visits(1000, 0);
  std::size_t calls = 0;
  auto body = [&](std::size_t b, std::size_t e) {
    ++calls;
    for (std::size_t i = b; i < e; ++i)
      ++visits[i];
  };
  CHECK(team.try_run(visits.size(), 64, body));
  CHECK(calls == 1); // no helper: no chunking, no atomics
  for (int v : visits)
    REQUIRE(v == 1);
  CHECK(team.helper_chunks() == 0);
}

TEST_CASE("work team: with a helper, every slot once, the helper's chunks from the back") {
  WorkTeam team;
  Helper helper(team);
  const std::thread::id owner = std::this_thread::get_id();
  for (int loop = 0; loop < 200; ++loop) {
    std::vector<std::atomic<int>> visits(1000);
    std::vector<std::atomic<int>> by_helper(16); // per chunk of 64
    std::atomic<int> helped{0};
    auto body = [&](std::size_t b, std::size_t e) {
      if (std::this_thread::get_id() != owner) {
        by_helper[b / 64].fetch_add(1);
        helped.fetch_add(1);
      }
      for (std::size_t i = b; i < e; ++i)
        visits[i].fetch_add(1);
      // In the first loop the owner holds its first chunk until the helper has taken one
      // (or 10 s have passed): the helper surely runs some chunks, however loaded the
      // machine.
      const auto t0 = std::chrono::steady_clock::now();
      while (loop == 0 && b == 0 && helped.load() == 0 &&
             std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10))
        std::this_thread::yield();
    };
    REQUIRE(team.try_run(visits.size(), 64, body));
    for (const auto& v : visits)
      REQUIRE(v.load() == 1);
    if (loop == 0) {
      // The helper took some chunks, and they are the last ones (it claims from the back,
      // the owner from the front, and they meet in between).
      std::size_t first_helped = 16;
      for (std::size_t c = 0; c < 16; ++c)
        if (by_helper[c].load() && first_helped == 16) first_helped = c;
      REQUIRE(first_helped < 16);
      for (std::size_t c = first_helped; c < 16; ++c)
        CHECK(by_helper[c].load() == 1);
    }
  }
  CHECK(team.helper_chunks() > 0);
}

TEST_CASE("work team: a loop posted from inside a loop is refused, and exceptions reach the "
          "owner") {
  WorkTeam team;
  Helper helper(team);
  std::atomic<int> refused{0};
  auto inner = [](std::size_t, std::size_t) {};
  auto outer = [&](std::size_t, std::size_t) {
    if (!team.try_run(100, 10, inner)) refused.fetch_add(1);
  };
  REQUIRE(team.try_run(640, 64, outer));
  CHECK(refused.load() == 10); // every chunk: the team was held by the outer loop
  auto throws = [](std::size_t b, std::size_t) {
    if (b == 640 - 64) throw std::runtime_error("last chunk");
  };
  CHECK_THROWS_WITH(team.try_run(640, 64, throws), "last chunk");
  // The team is usable again after the exception.
  std::vector<int> visits(640, 0);
  auto count = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      ++visits[i];
  };
  CHECK(team.try_run(visits.size(), 64, count));
  for (int v : visits)
    REQUIRE(v == 1);
}

TEST_CASE("work team: for_each_range and reduce_range on the team give the serial results") {
  WorkTeam team;
  ParallelPolicy serial, teamed;
  serial.serial_below = 1u << 30; // always one serial range
  teamed.serial_below = 0;
  teamed.grain = 37;
  teamed.team = &team;
  std::vector<double> in(5000);
  for (std::size_t i = 0; i < in.size(); ++i)
    in[i] = 1.0 / double(i + 1);
  auto square_all = [&](const ParallelPolicy& policy) {
    std::vector<double> out(in.size(), 0.0);
    for_each_slot(policy, in.size(), [&](std::size_t i) { out[i] = in[i] * in[i] + 0.5; });
    return out;
  };
  auto largest = [&](const ParallelPolicy& policy) {
    return reduce_range(
        policy, in.size(), 0.0,
        [&](std::size_t b, std::size_t e, double acc) {
          for (std::size_t i = b; i < e; ++i)
            acc = std::max(acc, in[i] * double(i % 97));
          return acc;
        },
        [](double a, double b) { return std::max(a, b); });
  };
  const auto expected = square_all(serial);
  const double expected_max = largest(serial);
  CHECK(square_all(teamed) == expected); // no helper yet: the team runs it alone
  CHECK(largest(teamed) == expected_max);
  Helper helper(team);
  for (int k = 0; k < 50; ++k) {
    REQUIRE(square_all(teamed) == expected);
    REQUIRE(largest(teamed) == expected_max);
  }
  CHECK(teamed.parallel_loops.load() == 51); // the for_each_slot calls
}
