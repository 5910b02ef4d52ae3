// Peak resident memory of this process, for the benchmarks' peak_rss_MB
// counter. A process-wide high-water mark: scripts/bench runs each benchmark
// group in its own process so that the figure belongs to that group.
#pragma once

#include <sys/resource.h>

namespace contactid::bench {

inline double peak_rss_megabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

}  // namespace contactid::bench
