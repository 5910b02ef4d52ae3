// parallel_for, its pieces and ordered_sum: every index runs once whatever the
// thread count, sums come out as the plain loop's, and a failure is reported
// as a single thread would report it.
#include "contactid/parallel/parallel_for.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "contactid/parallel/ordered_sum.hpp"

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

TEST(ParallelFor, ChunksCoverEveryIndexOnceInPiecesOfTheirSize) {
  for (unsigned threads : {1u, 2u, 3u})
    for (std::size_t count : {0u, 1u, 255u, 256u, 257u, 1000u}) {
      std::vector<std::atomic<int>> calls(count);
      std::atomic<int> short_pieces{0};
      parallel_for_chunks(count, 256, threads, [&](std::size_t begin, std::size_t end) {
        ASSERT_EQ(begin % 256, 0u);
        ASSERT_LT(begin, end);
        ASSERT_LE(end, count);
        if (end - begin != 256) {
          ++short_pieces;
          ASSERT_EQ(end, count) << "only the last piece may be short";
        }
        for (std::size_t i = begin; i < end; ++i) ++calls[i];
      });
      for (std::size_t i = 0; i < count; ++i)
        ASSERT_EQ(calls[i].load(), 1) << "index " << i << " of " << count << ", " << threads;
      EXPECT_LE(short_pieces.load(), 1);
    }
  EXPECT_THROW(parallel_for_chunks(10, 0, 1, [](std::size_t, std::size_t) {}),
               std::invalid_argument);
}

// Terms of wildly different sizes, so that any other order of addition
// changes the sum's bits: ordered_sum adds them as the plain loop does, over
// batch ends and piece ends, and says which term failed first.
TEST(OrderedSum, AddsInIndexOrderForAnyThreadCount) {
  auto term = [](std::size_t i) { return std::ldexp(1.0 + 0.1 * double(i % 7), int(i % 61) - 30); };
  for (std::size_t count : {0u, 1u, 300u, 5000u}) {
    double loop = 0.0;
    for (std::size_t i = 0; i < count; ++i) loop += term(i);
    for (unsigned threads : {1u, 2u, 3u})
      for (std::size_t batch : {1u, 7u, 1000u, 8192u}) {
        double sum = 0.0;
        std::size_t next = 0;
        ordered_sum<double>(
            count, threads, term,
            [&](double t) {
              sum += t;
              ++next;
            },
            batch, 64);
        EXPECT_EQ(next, count);
        EXPECT_EQ(sum, loop) << count << " terms, " << threads << " threads, batch " << batch;
      }
  }
  double sum = 0.0;
  try {
    ordered_sum<double>(
        5000, 3,
        [](std::size_t i) {
          if (i == 3000 || i == 4000) throw std::runtime_error(std::to_string(i));
          return 1.0;
        },
        [&](double t) { sum += t; }, 1000, 64);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "3000");
  }
  EXPECT_EQ(sum, 3000.0);  // the batches before the failing one were added
}

TEST(ParallelFor, ZeroThreadsMeansEveryCore) {
  EXPECT_GE(resolve_threads(0), 1u);
  EXPECT_EQ(resolve_threads(3), 3u);
}

}  // namespace
}  // namespace contactid
