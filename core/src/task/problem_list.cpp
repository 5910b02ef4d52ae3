#include "problem_list.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "contactid/errors.hpp"

namespace contactid::task_detail {
namespace {

std::vector<Problem> sorted_by_line(std::vector<Problem> problems) {
  std::stable_sort(problems.begin(), problems.end(),
                   [](const Problem& a, const Problem& b) { return a.line < b.line; });
  return problems;
}

std::string located_reason(const Problem& problem) {
  return problem.path.empty() ? problem.reason : problem.path + ": " + problem.reason;
}

}  // namespace

std::string format_problem(const std::string& source, const Problem& problem) {
  return located_message(source, problem.line, located_reason(problem));
}

void ProblemList::error(std::size_t line, std::string path, std::string reason) {
  errors_.push_back(Problem{line, std::move(path), std::move(reason)});
}

void ProblemList::warning(std::size_t line, std::string path, std::string reason) {
  warnings_.push_back(Problem{line, std::move(path), std::move(reason)});
}

std::vector<std::string> ProblemList::formatted_warnings() const {
  std::vector<std::string> out;
  for (const Problem& p : sorted_by_line(warnings_)) out.push_back(format_problem(source_, p));
  return out;
}

void ProblemList::throw_if_errors() const {
  if (errors_.empty()) return;
  const std::vector<Problem> errors = sorted_by_line(errors_);
  const Problem& first = errors.front();
  if (errors.size() == 1) throw ConfigError(source_, first.line, located_reason(first));
  std::string reason = std::to_string(errors.size()) + " problems in the task configuration:";
  for (const Problem& p : errors) {
    reason += '\n';  // appended separately: "\n" + string trips GCC 12's -Wrestrict (PR 105651)
    reason += format_problem(source_, p);
  }
  throw ConfigError(source_, first.line, reason);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rolling rows suffice: a transposition looks two rows back.
  const std::size_t n = b.size();
  std::vector<std::size_t> before(n + 1), previous(n + 1), current(n + 1);
  std::iota(previous.begin(), previous.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= n; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        current[j] = std::min(current[j], before[j - 2] + 1);
    }
    before.swap(previous);
    previous.swap(current);
  }
  return previous[n];
}

std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates,
                                         std::size_t max_distance) {
  std::optional<std::string> best;
  std::size_t best_distance = max_distance + 1;
  for (const std::string& candidate : candidates) {
    const std::size_t d = edit_distance(word, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string join_names(const std::vector<std::string>& names) {
  if (names.empty()) return "(none)";
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace contactid::task_detail
