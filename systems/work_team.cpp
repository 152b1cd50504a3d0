// SPDX-License-Identifier: MIT
#include "systems/work_team.hpp"
#include <thread>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace elbow {
namespace {

inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

} // namespace

bool WorkTeam::claim(bool from_back, std::size_t& chunk) {
  std::uint64_t range = unclaimed_.load(std::memory_order_relaxed);
  for (;;) {
    const std::uint64_t front = range & 0xffffffffu, back = range >> 32;
    if (front >= back) return false;
    const std::uint64_t next = from_back ? (front | (back - 1) << 32) : ((front + 1) | back << 32);
    if (unclaimed_.compare_exchange_weak(range, next, std::memory_order_relaxed)) {
      chunk = std::size_t(from_back ? back - 1 : front);
      return true;
    }
  }
}

void WorkTeam::take_chunks(bool helper) {
  std::size_t c = 0;
  while (claim(helper, c)) {
    const std::size_t begin = c * grain_;
    const std::size_t end = begin + grain_ < n_ ? begin + grain_ : n_;
    try {
      fn_(body_, begin, end);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
    if (helper) helper_chunks_.fetch_add(1, std::memory_order_relaxed);
    done_.fetch_add(1, std::memory_order_release); // publishes the chunk's writes
  }
}

void WorkTeam::run_posted(std::size_t n, std::size_t grain, Fn fn, void* body) {
  // No helper reads the fields while the generation is even (see serve), so they can be set.
  fn_ = fn;
  body_ = body;
  n_ = n;
  grain_ = grain;
  chunks_ = (n + grain - 1) / grain;
  unclaimed_.store(std::uint64_t(chunks_) << 32, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  error_ = nullptr;
  generation_.fetch_add(1, std::memory_order_seq_cst); // odd: posted
  take_chunks(false);
  while (done_.load(std::memory_order_acquire) < chunks_)
    spin_pause();
  generation_.fetch_add(1, std::memory_order_seq_cst); // even: closed
  // A helper that entered before the close may still read the fields: wait it out.
  while (inside_.load(std::memory_order_seq_cst) > 0)
    spin_pause();
  if (error_) std::rethrow_exception(error_);
}

bool WorkTeam::take_posted_chunks() {
  const std::uint64_t g = generation_.load(std::memory_order_acquire);
  if (g % 2 == 0) return false;
  const std::uint64_t range = unclaimed_.load(std::memory_order_relaxed); // a hint only
  if ((range & 0xffffffffu) >= (range >> 32)) return false;
  // Dekker with the owner's close: either we see the loop still open after announcing
  // ourselves, or the owner sees us inside and waits until we leave.
  inside_.fetch_add(1, std::memory_order_seq_cst);
  const bool open = generation_.load(std::memory_order_seq_cst) == g;
  if (open) take_chunks(true);
  inside_.fetch_sub(1, std::memory_order_seq_cst);
  return open;
}

void WorkTeam::serve(const std::atomic<bool>& stop) {
  serving_.fetch_add(1, std::memory_order_acq_rel);
  while (!stop.load(std::memory_order_acquire))
    if (!take_posted_chunks()) spin_pause();
  serving_.fetch_sub(1, std::memory_order_acq_rel);
}

} // namespace elbow
