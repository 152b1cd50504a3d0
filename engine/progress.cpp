// SPDX-License-Identifier: MIT
#include "engine/progress.hpp"
#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>

namespace elbow {

Progress::Progress(bool enabled, double end_time)
    : enabled_(enabled), tty_(enabled && isatty(fileno(stderr))), end_time_(end_time),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::print(double time, std::uint64_t step, bool final) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? double(step) / elapsed : 0.0;
  const double eta = time > 0 ? elapsed * (end_time_ - time) / time : 0.0;
  const std::string line = fmt::format("t = {:.4g} / {:.4g} s  step {}  {:.0f} steps/s  ETA {:.0f} s",
                                       time, end_time_, step, rate, final ? 0.0 : eta);
  if (tty_)
    fmt::print(stderr, "\r{:<79}{}", line, final ? "\n" : "");
  else
    fmt::print(stderr, "{}\n", line);
}

void Progress::update(double time, std::uint64_t step) {
  if (!enabled_) return;
  if (tty_) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    print(time, step, false);
  } else if (time >= end_time_ * next_decile_ / 10.0) {
    while (time >= end_time_ * next_decile_ / 10.0) ++next_decile_;
    if (next_decile_ <= 10) print(time, step, false);
  }
}

void Progress::finish() {
  if (tty_) fmt::print(stderr, "\r{:<79}\r", "");
}

} // namespace elbow
