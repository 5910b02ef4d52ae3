// Helpers shared by the task-config tests. Most cases start from the example
// file and change one thing in place, so the line of each problem is found in
// the changed text rather than written down by hand.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>

#include "contactid/errors.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid::test {

inline std::string example_path() {
  return std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml";
}

inline std::string data_path(const std::string& name) {
  return std::string(CONTACTID_SOURCE_DIR) + "/tests/unit/task/data/" + name;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::string example_text() { return read_file(example_path()); }

/// `text` with the first `from` replaced by `to`; a test failure when absent.
inline std::string replaced(std::string text, std::string_view from, std::string_view to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "text to replace not found: " << from;
    return text;
  }
  return text.replace(at, from.size(), to);
}

/// 1-based line of the first occurrence of `needle` (0 when absent).
inline std::size_t line_with(const std::string& text, std::string_view needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) {
    ADD_FAILURE() << "not found in the text: " << needle;
    return 0;
  }
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
}

struct Failure {
  std::string file;
  std::size_t line = 0;
  std::string what;
};

inline constexpr const char* kSource = "case.yaml";

/// The ConfigError parse_task_config throws for `yaml`, or nullopt.
inline std::optional<Failure> parse_failure(const std::string& yaml) {
  try {
    parse_task_config(yaml, kSource);
  } catch (const ConfigError& e) {
    return Failure{e.file(), e.line(), e.what()};
  }
  return std::nullopt;
}

/// True when one line of `message` reads "source:line: ..." and contains `reason`.
inline bool has_problem(const std::string& message, const std::string& source, std::size_t line,
                        std::string_view reason) {
  const std::string prefix = line == 0 ? source + ": " : source + ":" + std::to_string(line) + ": ";
  std::istringstream lines(message);
  for (std::string l; std::getline(lines, l);)
    if (l.rfind(prefix, 0) == 0 && l.find(reason) != std::string::npos) return true;
  return false;
}

/// Number of problems a ConfigError message reports.
inline std::size_t problem_count(const std::string& message) {
  const std::size_t colon = message.find(" problems in the task configuration:");
  if (colon == std::string::npos) return 1;
  const std::size_t start = message.rfind(' ', colon - 1) + 1;
  return std::stoul(message.substr(start, colon - start));
}

/// A line of the example file made bad, and what its message must say: the
/// parameter of the suite TaskBadLine, instantiated by each block's tests.
struct BadLine {
  const char* original;  // a line of the example file
  const char* changed;   // the same line with a bad value
  const char* reason;    // what the message must say, after "file:line: "
};

/// The parameter as ctest lists it: the changed line, not the struct's bytes
/// (its pointers differ from run to run).
inline void PrintTo(const BadLine& c, std::ostream* out) { *out << c.changed; }

class TaskBadLine : public testing::TestWithParam<BadLine> {};

/// Stable, readable test names (the default prints the struct's bytes).
inline std::string bad_line_name(const testing::TestParamInfo<BadLine>& info) {
  return "case" + std::to_string(info.index);
}

}  // namespace contactid::test

/// Expects `failure` (an optional<Failure>) to hold a problem at `line` with `reason`.
#define EXPECT_PROBLEM(failure, line, reason)                                               \
  do {                                                                                      \
    ASSERT_TRUE((failure).has_value()) << "no ConfigError thrown";                          \
    EXPECT_TRUE(::contactid::test::has_problem((failure)->what, ::contactid::test::kSource, \
                                               (line), (reason)))                           \
        << "expected line " << (line) << " with \"" << (reason) << "\" in:\n"               \
        << (failure)->what;                                                                 \
  } while (0)

/// Expects parsing `text` to fail with exactly one problem, `reason`, at the
/// line holding `needle`, and the failure to name that line and kSource.
#define EXPECT_ONLY_PROBLEM_AT(text, needle, reason)                                   \
  do {                                                                                 \
    const std::string text_ = (text);                                                  \
    const std::size_t line_ = ::contactid::test::line_with(text_, (needle));           \
    const auto failure_ = ::contactid::test::parse_failure(text_);                     \
    EXPECT_PROBLEM(failure_, line_, (reason));                                         \
    EXPECT_EQ(::contactid::test::problem_count(failure_->what), 1u) << failure_->what; \
    EXPECT_EQ(failure_->line, line_);                                                  \
    EXPECT_EQ(failure_->file, ::contactid::test::kSource);                             \
  } while (0)
