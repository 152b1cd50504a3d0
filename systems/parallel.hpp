// SPDX-License-Identifier: MIT
// Parallel loops over particle slots (or over chunks of them) with a fixed grain, and
// serial below a size where waking a second thread costs more than it saves (measured in
// bench/README.md: on the 2-core machine a parallel loop over ~5,000 particles is slower
// than a serial one). Every body writes only to its own slots, and the static partition
// gives each thread the same slots in every loop: deterministic, cache-friendly.
#pragma once
#include <cstddef>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace elbow {

inline constexpr std::size_t particle_grain = 1024; // particles per task
inline constexpr std::size_t serial_below = 8192;   // particles: smaller loops run serially

// `particles_per_item` > 1 when each item is a chunk of that many particles.
template <class Body>
void for_each_range(std::size_t n, Body&& body, std::size_t particles_per_item = 1) {
  if (n * particles_per_item < serial_below) {
    if (n > 0) body(std::size_t(0), n);
    return;
  }
  const std::size_t grain = std::max<std::size_t>(1, particle_grain / particles_per_item);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, grain),
      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); },
      tbb::static_partitioner());
}

template <class Body>
void for_each_slot(std::size_t n, Body&& body, std::size_t particles_per_item = 1) {
  for_each_range(
      n,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i != end; ++i)
          body(i);
      },
      particles_per_item);
}

// Grain of a parallel_reduce over particles (serial below `serial_below`).
inline std::size_t reduce_grain(std::size_t n) {
  return n < serial_below ? serial_below : particle_grain;
}

} // namespace elbow
