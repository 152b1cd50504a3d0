// SPDX-License-Identifier: MIT
// Progress of a long run: a live line on a terminal, plain log lines otherwise.
#pragma once
#include <chrono>
#include <cstdint>

namespace elbow {

class Progress {
public:
  Progress(bool enabled, double end_time);
  void update(double time, std::uint64_t step);
  void finish();

private:
  bool enabled_, tty_;
  double end_time_;
  int next_decile_ = 1;
  std::chrono::steady_clock::time_point start_, last_;
  void print(double time, std::uint64_t step, bool final);
};

} // namespace elbow
