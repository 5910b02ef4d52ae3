// Collects the problems of one configuration file so that all of them can be
// reported at once, and the helpers that make the messages name what exists.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace contactid::task_detail {

struct Problem {
  std::size_t line = 0;  ///< 1-based; 0 when not tied to a line
  std::string path;      ///< key path, e.g. "segmentation.window"
  std::string reason;
};

/// "file:line: path: reason" ("file: path: reason" for line 0).
std::string format_problem(const std::string& source, const Problem& problem);

class ProblemList {
 public:
  explicit ProblemList(std::string source) : source_(std::move(source)) {}

  void error(std::size_t line, std::string path, std::string reason);
  void warning(std::size_t line, std::string path, std::string reason);

  bool has_errors() const { return !errors_.empty(); }
  std::size_t error_count() const { return errors_.size(); }
  const std::string& source() const { return source_; }

  /// Warnings sorted by line, formatted.
  std::vector<std::string> formatted_warnings() const;

  /// Throws one ConfigError holding every error, sorted by line (stable, so
  /// problems on one line keep the order they were found in); returns when
  /// there is none.
  void throw_if_errors() const;

 private:
  std::string source_;
  std::vector<Problem> errors_;
  std::vector<Problem> warnings_;
};

/// Optimal-string-alignment distance: insertions, deletions, substitutions and
/// transpositions of neighbours each cost 1 ("widnow" is 1 from "window").
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` when it is within `max_distance` edits; the
/// first one in `candidates` on a tie.
std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates,
                                         std::size_t max_distance);

/// A number as a person would write it in the file ("0.1", "10000"), for messages.
std::string format_number(double value);

/// "a, b, c", or "(none)" for an empty list.
std::string join_names(const std::vector<std::string>& names);

}  // namespace contactid::task_detail
