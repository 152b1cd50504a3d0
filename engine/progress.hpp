// SPDX-License-Identifier: MIT
// Progress of a long run: a live line on a terminal, plain log lines otherwise. The ETA
// comes from the recent rate (a run whose pipe fills up slows down as it goes).
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace elbow {

// What a progress line shows besides the clock.
struct ProgressStatus {
  std::optional<std::size_t> particles; // in the pipe (DEM scenes)
  std::optional<double> pressure_drop;  // Pa, between the gas monitor stations
};

// Simulated seconds per wall second, exponentially weighted over the last `time_constant`
// wall seconds: after a change of pace the estimate follows within a few time constants,
// unlike the average since the start.
class RateEstimator {
public:
  explicit RateEstimator(double time_constant = 10.0) : tau_(time_constant) {}
  void add(double wall_seconds, double simulated_time);
  double rate() const { return rate_; } // 0 until two samples
  // Wall seconds to reach `end_time` at the recent rate (-1: no rate yet).
  double eta(double end_time) const;

private:
  double tau_, rate_ = 0, last_wall_ = 0, last_sim_ = 0;
  bool started_ = false, has_rate_ = false;
};

class Progress {
public:
  Progress(bool enabled, double end_time);
  void update(double time, std::uint64_t step, const std::function<ProgressStatus()>& status);
  void finish();

private:
  bool enabled_, tty_;
  double end_time_;
  int next_decile_ = 1;
  RateEstimator rate_;
  std::chrono::steady_clock::time_point start_, last_;
  void print(double time, std::uint64_t step, const ProgressStatus& status);
};

// One progress line: "t = 0.3 / 35 s  step 60000  9000 steps/s  812 in pipe  dp 41.2 Pa  ETA
// 1.2 h" (an ETA below 0: "ETA ?").
std::string progress_line(double time, double end_time, std::uint64_t step, double steps_per_second,
                          const ProgressStatus& status, double eta_seconds);

} // namespace elbow
