#include "contactid/segment/boundary_placement.hpp"

#include <limits>
#include <stdexcept>

namespace contactid {

namespace {

struct Run {
  std::size_t state;
  std::size_t start;  // first sample
};

std::vector<Run> runs_of(const std::vector<std::size_t>& path) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < path.size(); ++i)
    if (i == 0 || path[i] != path[i - 1]) runs.push_back({path[i], i});
  return runs;
}

bool possible(const Eigen::MatrixXd& scores, const DecoderNetwork& network, std::size_t i,
              std::size_t s) {
  return decoder_emission(scores(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s)),
                          network, s) > -std::numeric_limits<double>::infinity();
}

// The change between runs a (from `first`) and b (to `end`, exclusive) that
// minimises the expected mislabelled samples; `at` is the decoded one.
std::size_t best_change(const Eigen::MatrixXd& scores, const Eigen::MatrixXd& posteriors,
                        const DecoderNetwork& network, std::size_t a, std::size_t b,
                        std::size_t first, std::size_t at, std::size_t end) {
  const std::size_t keep = network.min_duration;
  const std::size_t lo = first + keep <= at ? first + keep : at;
  const std::size_t hi = end >= keep && end - keep >= at ? end - keep : at;
  const auto P = [&](std::size_t i, std::size_t s) {
    return posteriors(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s));
  };
  // Costs relative to the decoded change, candidates by their distance from
  // it (so that of equal costs the nearer stays, the left one first): a
  // change d samples left gives sample at - d to b (cost P_a - P_b there),
  // one d right gives sample at + d - 1 to a (P_b - P_a).
  std::size_t best = at;
  double best_cost = 0.0, left = 0.0, right = 0.0;
  bool left_open = true, right_open = true;
  for (std::size_t d = 1; left_open || right_open; ++d) {
    if (left_open && at >= lo + d && possible(scores, network, at - d, b)) {
      left += P(at - d, a) - P(at - d, b);
      if (left < best_cost) best_cost = left, best = at - d;
    } else {
      left_open = false;
    }
    if (right_open && at + d <= hi && possible(scores, network, at + d - 1, a)) {
      right += P(at + d - 1, b) - P(at + d - 1, a);
      if (right < best_cost) best_cost = right, best = at + d;
    } else {
      right_open = false;
    }
  }
  return best;
}

}  // namespace

std::vector<std::size_t> posterior_median_boundaries(const std::vector<std::size_t>& path,
                                                     const Eigen::MatrixXd& scores,
                                                     const Eigen::MatrixXd& posteriors,
                                                     const DecoderNetwork& network) {
  const auto n = static_cast<Eigen::Index>(path.size());
  const auto S = static_cast<Eigen::Index>(network.states.size());
  if (scores.rows() != n || posteriors.rows() != n || scores.cols() != S || posteriors.cols() != S)
    throw std::invalid_argument("posterior_median_boundaries: path, scores and posteriors differ");
  for (const std::size_t s : path)
    if (s >= network.states.size())
      throw std::invalid_argument("posterior_median_boundaries: a state index out of range");
  std::vector<Run> runs = runs_of(path);
  for (std::size_t r = 0; r + 1 < runs.size(); ++r) {
    const std::size_t end = r + 2 < runs.size() ? runs[r + 2].start : path.size();
    runs[r + 1].start = best_change(scores, posteriors, network, runs[r].state, runs[r + 1].state,
                                    runs[r].start, runs[r + 1].start, end);
  }
  std::vector<std::size_t> out(path.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::size_t end = r + 1 < runs.size() ? runs[r + 1].start : path.size();
    for (std::size_t i = runs[r].start; i < end; ++i) out[i] = runs[r].state;
  }
  return out;
}

}  // namespace contactid
