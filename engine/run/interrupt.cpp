// SPDX-License-Identifier: MIT
#include "engine/run/interrupt.hpp"
#include <atomic>
#include <csignal>

namespace elbow {
namespace {
// Async-signal-safe state: a lock-free atomic written by the handler, read by the loop.
std::atomic<int> requested_signal{0};
std::atomic<bool> requested{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  requested_signal.store(sig, std::memory_order_relaxed);
  requested.store(true, std::memory_order_relaxed);
}
} // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool interrupt_requested() {
  return requested.load(std::memory_order_relaxed);
}
int interrupt_signal() {
  return requested_signal.load(std::memory_order_relaxed);
}
void request_interrupt() {
  requested.store(true, std::memory_order_relaxed);
}
void clear_interrupt() {
  requested.store(false, std::memory_order_relaxed);
  requested_signal.store(0, std::memory_order_relaxed);
}

} // namespace elbow
