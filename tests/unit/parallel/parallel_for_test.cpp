// parallel_for: every index runs once whatever the thread count, and a
// failure is reported as a single thread would report it.
#include "contactid/parallel/parallel_for.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace contactid {
namespace {

TEST(ParallelFor, EveryIndexRunsExactlyOnceForAnyThreadCount) {
  for (unsigned threads : {1u, 2u, 3u, 8u}) {
    std::vector<std::atomic<int>> calls(1000);
    parallel_for(calls.size(), threads, [&](std::size_t i) { ++calls[i]; });
    for (std::size_t i = 0; i < calls.size(); ++i)
      ASSERT_EQ(calls[i].load(), 1) << "index " << i << " with " << threads << " threads";
  }
}

TEST(ParallelFor, MoreThanOneThreadRunsTheWork) {
  // Each call waits for the other: with two threads both arrive while the
  // other waits. Run on one thread, the first call gives up after the
  // deadline (a failure, not a hang until ctest's timeout).
  std::atomic<int> arrived{0};
  std::vector<std::thread::id> ids(2);
  std::vector<char> met(2, 0);  // not vector<bool>: its bits share words
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  parallel_for(2, 2, [&](std::size_t i) {
    ids[i] = std::this_thread::get_id();
    ++arrived;
    while (arrived.load() < 2 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::yield();
    met[i] = arrived.load() == 2;
  });
  EXPECT_NE(ids[0], ids[1]);
  EXPECT_TRUE(met[0] && met[1]) << "the two calls never overlapped";
}

TEST(ParallelFor, NothingToDoCallsNothing) {
  int calls = 0;
  parallel_for(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, TheLowestFailingIndexIsReported) {
  for (unsigned threads : {1u, 2u, 5u})
    for (int repeat = 0; repeat < 20; ++repeat) {
      std::vector<std::atomic<int>> calls(400);
      try {
        parallel_for(calls.size(), threads, [&](std::size_t i) {
          ++calls[i];
          if (i == 150 || i == 151 || i == 390) throw std::runtime_error(std::to_string(i));
        });
        FAIL() << "no exception with " << threads << " threads";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "150") << threads << " threads";
      }
      // What a single thread would have done before failing was all done.
      for (std::size_t i = 0; i <= 150; ++i) ASSERT_EQ(calls[i].load(), 1) << "index " << i;
    }
}

TEST(ParallelFor, ZeroThreadsMeansEveryCore) {
  EXPECT_GE(resolve_threads(0), 1u);
  EXPECT_EQ(resolve_threads(3), 3u);
}

}  // namespace
}  // namespace contactid
