// SPDX-License-Identifier: MIT
// Deterministic parallel helpers for the gas systems: fixed-range parallel loops that write
// disjoint outputs, and reductions over fixed blocks combined in a fixed order, so results
// are bitwise identical for any thread count.
#pragma once
#include <algorithm>
#include <cstddef>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <vector>

namespace elbow::gas {

// Cells per task: large enough that a 25k-cell grid is a handful of tasks, not hundreds.
inline constexpr std::size_t kGrain = 2048;

// body(begin, end) over [0, n) in chunks of at least kGrain.
template <class Body>
void parallel_blocks(std::size_t n, Body&& body, std::size_t grain = kGrain) {
  if (n <= grain) {
    if (n) body(std::size_t(0), n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

// Deterministic reduction: term(begin, end) -> partial value over fixed blocks of
// kGrain, combined sequentially with combine(a, b) in block order.
template <class T, class Term, class Combine>
T deterministic_reduce(std::size_t n, T identity, Term&& term, Combine&& combine) {
  const std::size_t nb = (n + kGrain - 1) / kGrain;
  if (nb <= 1) return n ? combine(identity, term(std::size_t(0), n)) : identity;
  std::vector<T> part(nb, identity);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, nb, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b)
          part[b] = term(b * kGrain, std::min(n, (b + 1) * kGrain));
      },
      tbb::simple_partitioner());
  T acc = identity;
  for (const T& v : part)
    acc = combine(acc, v);
  return acc;
}

template <class Term>
double deterministic_sum(std::size_t n, Term&& term) {
  return deterministic_reduce<double>(n, 0.0, term, [](double a, double b) { return a + b; });
}
template <class Term>
double deterministic_max(std::size_t n, Term&& term) {
  return deterministic_reduce<double>(n, 0.0, term,
                                      [](double a, double b) { return std::max(a, b); });
}

} // namespace elbow::gas
