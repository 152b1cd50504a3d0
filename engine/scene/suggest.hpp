// SPDX-License-Identifier: MIT
// "Did you mean ...?": the nearest of a list of names to what was typed (edit distance).
#pragma once
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace elbow {

// Levenshtein distance (insertions, deletions, substitutions each cost 1).
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The candidate nearest to `typed`, if it is fewer than `max_distance` edits away; the
// first one wins a tie. Empty when none is near enough.
template <class Range>
std::string nearest_name(std::string_view typed, const Range& candidates,
                         std::size_t max_distance = 4) {
  std::string best;
  std::size_t best_d = max_distance;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(typed, c);
    if (d < best_d) best_d = d, best = std::string(c);
  }
  return best;
}

} // namespace elbow
