// parallel_for carries an exception out of its OpenMP region (one leaving a region ends the process) and skips the
// items not yet started once one has failed; the library sets no process-wide thread count.
#include <catch2/catch.hpp>

#include <omp.h>

#include <atomic>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "c3reg/config.h"
#include "c3reg/parallel_for.h"
#include "c3reg/registration.h"
#include "c3reg/run_config.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

TEST_CASE("parallel_for rethrows the first exception after every thread has stopped, and skips the rest") {
  std::atomic<int> ran{0};
  const auto run = [&](int threads) {
    c3reg::parallel_for(100000, threads, [&](int i) {
      ++ran;
      if (i == 10) throw std::runtime_error("item 10 failed");
    });
  };
  CHECK_THROWS_WITH(run(2), "item 10 failed");
  // On one thread the items run in order, so exactly the eleven up to the failure run; without the skip all 100000
  // would. (On two, how many the other thread starts before it sees the failure depends on the scheduler.)
  ran = 0;
  CHECK_THROWS_WITH(run(1), "item 10 failed");
  CHECK(ran.load() == 11);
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

TEST_CASE("a registration with threads: 1 leaves the process's OpenMP thread count as it was") {
  // The library used to call omp_set_num_threads(run.threads), which every later parallel region of the caller
  // inherited; the count now travels as arguments and component parameters.
  const int before = omp_get_max_threads();
  c3reg_test::TempDir dir("threads_untouched");
  c3reg::RunConfig run = c3reg::resolve_run_config(
      c3reg::Config::load(c3reg_test::small_sequence_dir() + "/config.yaml",
                          {"threads=1", "registration.scales=[0.5]", "registration.write_overlays=false",
                           "quality.frame_scores=false", "optimizer={plugin: cmaes, population: 8, max_generations: 2}"}),
      c3reg_test::test_registry());
  c3reg::RegisterOptions options;
  options.out_dir = dir / "out";
  options.quiet = true;
  std::ostringstream log;
  c3reg::run_registration(run, c3reg_test::test_registry(), options, log);
  CHECK(std::filesystem::exists(dir / "out/result.yaml"));
  CHECK(omp_get_max_threads() == before);
}
