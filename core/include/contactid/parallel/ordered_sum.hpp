// Sums whose terms are costly and independent, computed on several threads
// and added in index order: floating-point addition is not associative, so
// adding in the order the threads finish would make the sum depend on them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "contactid/parallel/parallel_for.hpp"

namespace contactid {

/// Terms held at once by default: enough to keep the threads busy between
/// the in-order additions, small enough that per-sample matrices stay a few
/// MB.
inline constexpr std::size_t kOrderedBatch = 8192;

/// Calls add(term(i)) for i = 0, 1, ..., count - 1, in that order, with the
/// terms computed on up to `threads` threads (resolve_threads) a batch at a
/// time: the result is that of the plain loop, to the bit, for any number
/// of threads, and at most `batch` terms are held at once. term(i) must
/// only read shared state; add runs on the calling thread and may move
/// from the term it is given (it is not read again). A term that throws is
/// rethrown as parallel_for does. "Sum" is any fold: appending to a vector
/// in index order is one.
template <class Term, class MakeTerm, class AddTerm>
void ordered_sum(std::size_t count, unsigned threads, MakeTerm&& term, AddTerm&& add,
                 std::size_t batch = kOrderedBatch, std::size_t chunk = 256) {
  std::vector<Term> terms(std::min(count, batch));
  for (std::size_t first = 0; first < count; first += batch) {
    const std::size_t n = std::min(batch, count - first);
    parallel_for_chunks(n, chunk, threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t j = begin; j < end; ++j) terms[j] = term(first + j);
    });
    for (std::size_t j = 0; j < n; ++j) add(terms[j]);
  }
}

}  // namespace contactid
