// SPDX-License-Identifier: MIT
// A spinning team for the short particle loops of the DEM sub-steps (docs/architecture.md,
// "The worker team"). A DEM step is ~15 loops of 5-60 us each over ~2,000 particles: a
// oneTBB parallel_for has to wake a sleeping worker for each (~10 us on the 2-core machine,
// more than the loop saves), so the second core never helped. Here a helper thread that has
// nothing else to do (the gas thread once its step is done) spins in serve() and takes
// chunks of whatever loop the owner posts, at the cost of two atomic operations per chunk. The
// owner takes chunks from the front and the helper from the back, so each keeps nearly the same
// particles in its own cache from loop to loop.
//
// Results do not depend on the team: every loop body writes only its own slots, and the
// chunks are fixed by the loop, not by who runs them (a chunk is the same range whichever
// thread takes it).
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>

namespace elbow {

class WorkTeam {
public:
  // Runs body(begin, end) over [0, n) in chunks of `grain` with the helpers now serving, or
  // alone when none is. False, having run nothing, when another loop holds the team (the
  // caller then runs its loop another way). Exceptions of the body reach the caller.
  template <class Body>
  bool try_run(std::size_t n, std::size_t grain, Body& body) {
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true, std::memory_order_acquire)) return false;
    struct Release {
      std::atomic<bool>& busy;
      ~Release() { busy.store(false, std::memory_order_release); }
    } release{busy_};
    if (serving_.load(std::memory_order_acquire) == 0 || n <= grain ||
        n / grain >= 0xffffffffu) { // (chunk indices are 32-bit)
      body(std::size_t(0), n);
      return true;
    }
    run_posted(n, grain, &call<Body>, &body);
    return true;
  }

  // Helper side: spin, taking chunks of the posted loops, until `stop` is set. The caller
  // must not be the thread that will set `stop` (it would wait on itself).
  void serve(const std::atomic<bool>& stop);

  // Chunks run by helpers, for the tests and the summary (evidence that the team helped).
  std::uint64_t helper_chunks() const { return helper_chunks_.load(std::memory_order_relaxed); }
  bool has_helpers() const { return serving_.load(std::memory_order_acquire) > 0; }

private:
  using Fn = void (*)(void* body, std::size_t begin, std::size_t end);
  template <class Body>
  static void call(void* body, std::size_t begin, std::size_t end) {
    (*static_cast<Body*>(body))(begin, end);
  }
  bool take_posted_chunks(); // joins the posted loop, if any; false if none
  void run_posted(std::size_t n, std::size_t grain, Fn fn, void* body);
  void take_chunks(bool helper); // both sides: run chunks until none is left
  bool claim(bool from_back, std::size_t& chunk);

  std::atomic<bool> busy_{false};
  std::atomic<int> serving_{0};
  // Odd: a loop is posted and its fields below are fixed; even: none is.
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> inside_{0}; // helpers reading the posted fields
  Fn fn_ = nullptr;
  void* body_ = nullptr;
  std::size_t n_ = 0, grain_ = 1, chunks_ = 0;
  // The unclaimed chunks [front, back), packed (front low, back high) so one CAS claims: the
  // owner takes from the front, helpers from the back, so in loop after loop each thread
  // gets nearly the same chunks and finds their particles in its own cache.
  std::atomic<std::uint64_t> unclaimed_{0};
  std::atomic<std::size_t> done_{0};
  std::atomic<std::uint64_t> helper_chunks_{0};
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

} // namespace elbow
