// SPDX-License-Identifier: MIT
// Visiting the few set flags of a screen (outlet, probes, payments): a word of eight flags
// at a time, so that the particles a screen passes (a few in a thousand) cost the scan and
// the others almost nothing.
#pragma once
#include <cstdint>
#include <cstring>

namespace elbow {

// Calls visit(i) for each i in [begin, end) with flags[i] != 0, in increasing i.
template <class Flag, class Visit>
void for_each_flagged(const Flag* flags, std::size_t begin, std::size_t end, Visit&& visit) {
  static_assert(sizeof(Flag) == 1, "one byte per flag");
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, flags + i, 8);
    if (word == 0) continue;
    for (std::size_t k = i; k < i + 8; ++k)
      if (flags[k]) visit(k);
  }
  for (; i < end; ++i)
    if (flags[i]) visit(i);
}

} // namespace elbow
