// contactid-estimate --stream (docs/streaming.md): pose CSV lines in as they
// arrive, one JSON line per sample (or every Nth) out, a final JSON line at
// the end of input or on SIGINT / SIGTERM.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace contactid::app {

struct StreamRequest {
  std::string task;
  std::string prior;  ///< RESULT.json of an offline run, empty: none
  std::string input;  ///< a pose CSV to read as a stream, empty: standard input
  std::vector<std::string> plugin_dirs;
  std::size_t every = 1;  ///< a line for every Nth sample (the first, N+1-th, ...)
};

/// Runs the stream to its end and returns the exit code (0 also after an
/// interrupt). Bad data, config and plugin problems throw the contactid
/// errors, which main() maps to its exit codes as for file input.
int run_stream(const StreamRequest& request, std::ostream& out, std::ostream& err);

}  // namespace contactid::app
