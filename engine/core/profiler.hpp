// SPDX-License-Identifier: MIT
// Wall time and call count per system, gathered by the scheduler around each node.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace elbow {

struct ProfileEntry {
  std::string name;
  double seconds = 0;
  std::uint64_t calls = 0;
};

class Profiler {
public:
  // Returns the slot of `name`, adding it if new (set-up time only; not thread safe).
  std::size_t slot(const std::string& name);
  // Each slot is written by one node at a time (a node never runs concurrently with itself).
  void record(std::size_t slot, double seconds) {
    entries_[slot].seconds += seconds;
    entries_[slot].calls += 1;
  }
  const std::vector<ProfileEntry>& entries() const { return entries_; }
  double total_seconds() const;
  // A table sorted by time, with per-call microseconds and the share of the total.
  std::string table(double wall_seconds) const;

private:
  std::vector<ProfileEntry> entries_;
};

using ProfileClock = std::chrono::steady_clock;

} // namespace elbow
