// parallel_for carries an exception out of its OpenMP region (one leaving a region ends the process) and skips the
// items not yet started once one has failed.
#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>

#include "c3reg/parallel_for.h"

TEST_CASE("parallel_for rethrows the first exception after every thread has stopped, and skips the rest") {
  std::atomic<int> ran{0};
  const auto run = [&] {
    c3reg::parallel_for(100000, 2, [&](int i) {
      ++ran;
      if (i == 10) throw std::runtime_error("item 10 failed");
    });
  };
  CHECK_THROWS_WITH(run(), "item 10 failed");
  CHECK(ran.load() >= 11);
  CHECK(ran.load() < 1000);  // with two threads a handful more start at most; without the skip all 100000 would run
}

TEST_CASE("parallel_for nested in another parallel region runs every item and still carries an exception out") {
  std::atomic<int> ran{0};
  int outer_threads = 0, caught = 0;
#pragma omp parallel num_threads(2) reduction(+ : outer_threads, caught)
  {
    ++outer_threads;
    try {
      c3reg::parallel_for(50, 2, [&](int i) {
        ++ran;
        if (i == 49) throw std::runtime_error("last");
      });
    } catch (const std::runtime_error&) {
      ++caught;
    }
  }
  CHECK(caught == outer_threads);
  CHECK(ran.load() == 50 * outer_threads);  // each outer thread ran all of its own loop: nested loops run serially
}
