// Independent pieces of work spread over the machine's cores, with results
// that do not depend on how many threads ran them.
#pragma once

#include <cstddef>
#include <functional>

namespace contactid {

/// The number of threads a request of `requested` means: 0 is every
/// hardware thread the machine reports (at least 1).
unsigned resolve_threads(unsigned requested);

/// Calls work(i) once for every i in [0, count), on up to `threads` threads
/// (resolve_threads; 1 runs them in order on the calling thread). Each call
/// must only write what belongs to its own i, so that the results are the
/// same for any number of threads; the caller combines them in index order.
///
/// If calls throw, the exception of the lowest failing index is rethrown
/// once every call below it has run: the same error a single thread, which
/// stops at the first failure, would report. Calls above it may or may not
/// have run.
void parallel_for(std::size_t count, unsigned threads,
                  const std::function<void(std::size_t)>& work);

/// parallel_for over [0, count) in pieces of `chunk` consecutive indices
/// (the last one shorter): work(begin, end) for each piece, so that work on
/// single indices too small to hand to a thread one at a time can keep its
/// scratch buffers for a piece. The same contract as parallel_for.
void parallel_for_chunks(std::size_t count, std::size_t chunk, unsigned threads,
                         const std::function<void(std::size_t, std::size_t)>& work);

}  // namespace contactid
