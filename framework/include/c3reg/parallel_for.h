// A loop over independent items (frames, image rows, candidates) on OpenMP threads that lets an exception out: one
// must not leave an OpenMP region (it would end the process), so the first is kept and rethrown once every thread
// has stopped. Items not yet started when one fails are skipped: a population of 500 renders does not run on after
// its first failure.
#pragma once

#include <atomic>
#include <exception>
#include <mutex>

namespace c3reg {

// Runs body(i) for i in [0, n) on `threads` threads, one item at a time each (items may differ in cost). Nested in
// another OpenMP region it runs on that region's thread alone.
template <class Body>
void parallel_for(int n, int threads, Body body) {
  std::exception_ptr first;
  std::mutex mutex;
  std::atomic<bool> failed{false};
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    if (failed.load(std::memory_order_relaxed)) continue;
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first) first = std::current_exception();
      failed.store(true, std::memory_order_relaxed);
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace c3reg
