#include "contactid/parallel/parallel_for.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

namespace contactid {

unsigned resolve_threads(unsigned requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

void parallel_for(std::size_t count, unsigned threads,
                  const std::function<void(std::size_t)>& work) {
  const std::size_t workers = std::min<std::size_t>(resolve_threads(threads), count);
  if (workers <= 1) {
    for (std::size_t i = 0; i < count; ++i) work(i);
    return;
  }
  // Indices are handed out in increasing order, so every index below the
  // lowest failure is taken by some worker: that failure is the one a
  // single thread would have met first.
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> lowest_failure{count};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto run = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      if (i > lowest_failure.load()) continue;
      try {
        work(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (i < lowest_failure.load()) {
          lowest_failure = i;
          failure = std::current_exception();
        }
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) {
    try {
      pool.emplace_back(run);
    } catch (const std::system_error&) {
      break;  // no more threads to be had: the ones running share the work
    }
  }
  run();  // the calling thread is one of the workers
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

void parallel_for_chunks(std::size_t count, std::size_t chunk, unsigned threads,
                         const std::function<void(std::size_t, std::size_t)>& work) {
  if (chunk == 0) throw std::invalid_argument("parallel_for_chunks: a chunk of 0 indices");
  const std::size_t pieces = count / chunk + (count % chunk != 0);
  parallel_for(pieces, threads,
               [&](std::size_t p) { work(p * chunk, std::min(count, (p + 1) * chunk)); });
}

}  // namespace contactid
