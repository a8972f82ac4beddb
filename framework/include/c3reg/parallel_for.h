// A loop over independent items (frames) on OpenMP threads that lets a c3reg::Error out: an exception must not
// leave an OpenMP region, so the first one is kept and rethrown once every thread has stopped.
#pragma once

#include <exception>
#include <mutex>

namespace c3reg {

// Runs body(i) for i in [0, n) on `threads` threads, one item at a time each (items may differ in cost).
template <class Body>
void parallel_for(int n, int threads, Body body) {
  std::exception_ptr first;
  std::mutex mutex;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace c3reg
