// SPDX-License-Identifier: MIT
// Parallel loops over particle slots (or over chunks of them) with a fixed grain, and
// serial below a size where waking a second thread costs more than it saves (measured in
// bench/README.md: on the 2-core machine a parallel loop over ~5,000 particles is slower
// than a serial one; the size is dem.serial_below, and the particles per task
// dem.parallel_grain, which tests lower to run the parallel path on small scenes). Every body
// writes only to its own slots, and the static partition gives each thread the same slots in every
// loop: deterministic, cache-friendly.
#pragma once
#include "components/settings.hpp"
#include "systems/work_team.hpp"
#include <cstddef>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <thread>
#include <vector>

namespace elbow {

// What a loop does per particle, for the team (systems/work_team.hpp): a streaming loop (a
// few loads and stores per particle: the kicks, the screens) stays on the owner, because
// splitting it moves half the particles' cache lines to the other core and back again for
// the serial systems that read them all, which costs more than the loop (measured in
// docs/architecture.md, "The worker team"); a compute loop (contact and gas-state work,
// ~100 ns and more per particle) is split. oneTBB splits both.
enum class LoopCost { streaming, compute };

// `particles_per_item` > 1 when each item is a chunk of that many particles.
template <class Body>
void for_each_range(const ParallelPolicy& policy, std::size_t n, Body&& body,
                    std::size_t particles_per_item = 1, LoopCost cost = LoopCost::streaming) {
  if (n == 0) return;
  if (n * particles_per_item < policy.serial_below) {
    body(std::size_t(0), n);
    return;
  }
  const std::size_t grain = std::max<std::size_t>(1, policy.grain / particles_per_item);
  policy.parallel_loops.fetch_add(1, std::memory_order_relaxed);
  if (policy.team && cost == LoopCost::streaming) {
    body(std::size_t(0), n);
    return;
  }
  const std::thread::id caller = std::this_thread::get_id();
  auto counted = [&](std::size_t begin, std::size_t end) {
    if (std::this_thread::get_id() != caller)
      policy.helper_chunks.fetch_add(1, std::memory_order_relaxed);
    body(begin, end);
  };
  if (policy.team) { // the spinning team, alone while no helper serves
    if (!policy.team->try_run(n, grain, counted)) body(std::size_t(0), n); // team busy: alone
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, grain),
      [&](const tbb::blocked_range<std::size_t>& r) { counted(r.begin(), r.end()); },
      tbb::static_partitioner());
}

template <class Body>
void for_each_slot(const ParallelPolicy& policy, std::size_t n, Body&& body,
                   std::size_t particles_per_item = 1, LoopCost cost = LoopCost::streaming) {
  for_each_range(
      policy, n,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i != end; ++i)
          body(i);
      },
      particles_per_item, cost);
}

// Particle ranges of `grain` run as tasks (auto partitioner, so an idle thread takes what it
// can), or one serial range below `serial_below`: for loops whose cost per particle is high
// enough that a small population pays for the tasks (the coupling kernels).
// With a `team`, the loop runs on it (systems/work_team.hpp) unless another loop holds it.
template <class Body>
void for_each_particle_range(std::size_t n, std::size_t serial_below, std::size_t grain,
                             Body&& body, WorkTeam* team = nullptr) {
  if (n < serial_below) {
    if (n > 0) body(std::size_t(0), n);
    return;
  }
  if (team) {
    if (!team->try_run(n, grain, body)) body(std::size_t(0), n); // team busy: alone
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

// Grain of a parallel_reduce over particles (one range below `serial_below`).
inline std::size_t reduce_grain(const ParallelPolicy& policy, std::size_t n) {
  return n < policy.serial_below ? std::max<std::size_t>(1, policy.serial_below)
                                 : std::max<std::size_t>(1, policy.grain);
}

// A reduction over particle slots: body(begin, end, acc) folds a range into acc, join(a, b)
// combines two results (in oneTBB's tree order: `join` must not depend on the order, as for
// counts and min/max). With a team it is a streaming loop: one range on the caller.
template <class T, class Body, class Join>
T reduce_range(const ParallelPolicy& policy, std::size_t n, const T& identity, Body&& body,
               Join&& join) {
  if (policy.team) return body(std::size_t(0), n, identity); // a streaming loop (see LoopCost)
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, reduce_grain(policy, n)), identity,
      [&](const tbb::blocked_range<std::size_t>& r, T acc) {
        return body(r.begin(), r.end(), std::move(acc));
      },
      join);
}

} // namespace elbow
