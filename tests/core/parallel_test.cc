// core::parallelFor: every index exactly once, per-thread state, the first error
// rethrown, and results that do not depend on the thread count.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/parallel.h"

namespace biped::core {
namespace {

TEST(ParallelFor, EveryIndexOnceOnAnyNumberOfThreads) {
  for (int threads : {1, 2, 3, 8, 100}) {
    for (long n : {0L, 1L, 7L, 1000L}) {
      std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
      std::atomic<int> states{0};
      parallelFor(
          n, threads, [&] { return ++states; },
          [&](long i, int&) { hits[static_cast<size_t>(i)]++; });
      for (long i = 0; i < n; ++i) ASSERT_EQ(hits[static_cast<size_t>(i)], 1) << threads << " " << n;
      EXPECT_LE(states, std::max<long>(1, std::min<long>(threads, n)));
    }
  }
}

TEST(ParallelFor, StateIsPerThread) {
  std::atomic<int> concurrent_misuse{0};
  parallelFor(
      200, 4, [] { return std::this_thread::get_id(); },
      [&](long, std::thread::id& owner) {
        if (owner != std::this_thread::get_id()) ++concurrent_misuse;
      });
  EXPECT_EQ(concurrent_misuse, 0);
}

TEST(ParallelFor, FirstErrorIsRethrownAndStopsTheRest) {
  // Not a race against the clock: no index after 10 runs before index 10 has thrown,
  // and each one after it takes a millisecond, so the other worker could only finish
  // the remaining 99 989 if the stop never came (about 100 s).
  std::atomic<long> done{0};
  std::atomic<bool> thrown{false};
  EXPECT_THROW(parallelFor(
                   100000, 2, [] { return 0; },
                   [&](long i, int&) {
                     if (i == 10) {
                       thrown = true;
                       throw std::runtime_error("index 10");
                     }
                     if (i > 10) {
                       while (!thrown) std::this_thread::yield();
                       std::this_thread::sleep_for(std::chrono::milliseconds(1));
                     }
                     ++done;
                   }),
               std::runtime_error);
  EXPECT_LT(done, 100000 - 1);
  EXPECT_THROW(parallelFor(5, 2, []() -> int { throw std::logic_error("state"); }, [](long, int&) {}),
               std::logic_error);
}

TEST(ParallelFor, ResultsDoNotDependOnTheThreadCount) {
  auto run = [](int threads) {
    std::vector<double> out(500);
    parallelFor(
        500, threads, [] { return 0; },
        [&](long i, int&) { out[static_cast<size_t>(i)] = std::sin(0.37 * i) * std::exp(-1e-3 * i); });
    return out;
  };
  EXPECT_EQ(run(1), run(2));
  EXPECT_EQ(run(1), run(7));
}

}  // namespace
}  // namespace biped::core
