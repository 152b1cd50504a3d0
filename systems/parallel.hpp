// SPDX-License-Identifier: MIT
// Parallel loops over particle slots with a fixed grain, so small scenes are not
// swamped by task overhead. Every body writes only to its own slots: deterministic.
#pragma once
#include <cstddef>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace elbow {

inline constexpr std::size_t particle_grain = 512; // particles per task (see bench/)

template <class Body>
void for_each_slot(std::size_t n, Body&& body, std::size_t grain = particle_grain) {
  if (n <= grain) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    },
                    tbb::static_partitioner());
}

// The same over contiguous ranges [begin, end), for bodies that loop (and vectorise) themselves.
template <class Body>
void for_each_range(std::size_t n, Body&& body, std::size_t grain = particle_grain) {
  if (n <= grain) {
    if (n > 0) body(std::size_t(0), n);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, grain),
      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); },
      tbb::static_partitioner());
}

} // namespace elbow
