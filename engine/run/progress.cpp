// SPDX-License-Identifier: MIT
#include "engine/run/progress.hpp"
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>

namespace elbow {

void RateEstimator::add(double wall, double sim) {
  last_sim_ = sim;
  if (!started_) {
    seg_wall_ = wall, seg_sim_ = sim, started_ = true;
    return;
  }
  if (wall - seg_wall_ < min_segment_ || !(sim > seg_sim_)) return;
  prev_cost_ = cost_, prev_mid_ = mid_;
  cost_ = (wall - seg_wall_) / (sim - seg_sim_);
  mid_ = 0.5 * (sim + seg_sim_);
  ++segments_;
  seg_wall_ = wall, seg_sim_ = sim;
}

double RateEstimator::eta(double end_time) const {
  if (segments_ == 0) return -1.0;
  const double left = std::max(0.0, end_time - last_sim_);
  // cost(s) = cost_ + slope (s - mid_), slope from the last two segments, never negative
  const double slope = segments_ >= 2 && mid_ > prev_mid_
                           ? std::max(0.0, (cost_ - prev_cost_) / (mid_ - prev_mid_))
                           : 0.0;
  return left * (cost_ + slope * (0.5 * (end_time + last_sim_) - mid_));
}

namespace {
std::string duration_text(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}
} // namespace

std::string progress_line(double time, double end_time, std::uint64_t step, double steps_per_second,
                          const ProgressStatus& status, double eta_seconds) {
  std::string line = fmt::format("t = {:.4g} / {:.4g} s  step {}  {:.0f} steps/s", time, end_time,
                                 step, steps_per_second);
  if (status.particles) line += fmt::format("  {} in pipe", *status.particles);
  if (status.pressure_drop) line += fmt::format("  dp {:.4g} Pa", *status.pressure_drop);
  line += "  ETA " + (eta_seconds >= 0 ? duration_text(eta_seconds) : std::string("?"));
  return line;
}

Progress::Progress(bool enabled, double end_time)
    : enabled_(enabled), tty_(enabled && isatty(fileno(stderr))), end_time_(end_time),
      start_(std::chrono::steady_clock::now()), last_(start_) {
  rate_.add(0.0, 0.0);
}

void Progress::print(double time, std::uint64_t step, const ProgressStatus& status) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  rate_.add(elapsed, time);
  const double steps_per_second = elapsed > 0 ? double(step) / elapsed : 0.0;
  const double eta = time >= end_time_ ? 0.0 : rate_.eta(end_time_);
  const std::string line = progress_line(time, end_time_, step, steps_per_second, status, eta);
  if (tty_)
    fmt::print(stderr, "\r{:<99}", line);
  else
    fmt::print(stderr, "{}\n", line);
}

void Progress::update(double time, std::uint64_t step,
                      const std::function<ProgressStatus()>& status) {
  if (!enabled_) return;
  if (tty_) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    print(time, step, status());
  } else if (time >= end_time_ * next_decile_ / 10.0) {
    while (time >= end_time_ * next_decile_ / 10.0)
      ++next_decile_;
    if (next_decile_ <= 11) print(time, step, status());
  }
}

void Progress::finish() {
  if (tty_) fmt::print(stderr, "\r{:<99}\r", "");
}

} // namespace elbow
