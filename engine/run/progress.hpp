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
// The ETA from the recent cost of simulated time and its trend. Samples (wall seconds,
// simulated time) are grouped into segments of at least `min_segment` wall seconds; each
// segment's cost is wall seconds per simulated second. The ETA extrapolates the last cost
// along the trend of the last two segments (a pipe that fills up gets steadily slower, so
// the recent rate alone is still optimistic); a falling cost is not extrapolated.
class RateEstimator {
public:
  explicit RateEstimator(double min_segment = 1.0) : min_segment_(min_segment) {}
  void add(double wall_seconds, double simulated_time);
  // Simulated seconds per wall second of the last segment (0 until one is complete).
  double rate() const { return cost_ > 0 ? 1.0 / cost_ : 0.0; }
  // Wall seconds to reach `end_time` (-1: no rate yet).
  double eta(double end_time) const;

private:
  double min_segment_;
  double seg_wall_ = 0, seg_sim_ = 0; // start of the open segment
  double last_sim_ = 0;               // latest sample
  double cost_ = 0, mid_ = 0;         // last complete segment: cost and centre (sim time)
  double prev_cost_ = 0, prev_mid_ = 0;
  bool started_ = false;
  int segments_ = 0;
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
