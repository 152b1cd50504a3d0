// SPDX-License-Identifier: MIT
#include "engine/core/profiler.hpp"
#include <algorithm>
#include <fmt/format.h>

namespace elbow {

std::size_t Profiler::slot(const std::string& name) {
  for (std::size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].name == name) return i;
  entries_.push_back({name, 0.0, 0});
  return entries_.size() - 1;
}

double Profiler::total_seconds() const {
  double t = 0;
  for (const auto& e : entries_)
    t += e.seconds;
  return t;
}

std::string Profiler::table(double wall_seconds) const {
  std::vector<ProfileEntry> sorted = entries_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.seconds > b.seconds; });
  std::string out = fmt::format("{:<28} {:>10} {:>12} {:>12} {:>7}\n", "system", "calls",
                                "total [s]", "per call[us]", "share");
  for (const auto& e : sorted) {
    const double per_call = e.calls ? 1e6 * e.seconds / double(e.calls) : 0.0;
    const double share = wall_seconds > 0 ? 100.0 * e.seconds / wall_seconds : 0.0;
    out += fmt::format("{:<28} {:>10} {:>12.4f} {:>12.3f} {:>6.1f}%\n", e.name, e.calls, e.seconds,
                       per_call, share);
  }
  return out;
}

} // namespace elbow
