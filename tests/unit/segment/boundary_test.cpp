// Boundary placement at the posterior median against a from-scratch
// oracle: each change's every admissible position costed by the formula of
// boundary_placement.hpp, directly from the posteriors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "contactid/segment/boundary_placement.hpp"

namespace contactid {
namespace {

DecoderNetwork chain_network(std::size_t min_duration) {
  DecoderNetwork n;
  n.states = {"free", "a", "b"};
  n.allowed = {{0, 1, 0}, {1, 0, 1}, {1, 0, 0}};  // free -> a -> b -> free, a -> free
  n.min_duration = min_duration;
  n.switch_cost = 4.0;
  n.initial_cost = 10.0;
  return n;
}

double expected_wrong(const Eigen::MatrixXd& P, std::size_t first, std::size_t j, std::size_t end,
                      std::size_t a, std::size_t b) {
  double c = 0.0;
  for (std::size_t i = first; i < end; ++i)
    c += 1.0 - P(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i < j ? a : b));
  return c;
}

// The rule as the header states it, written out: every position of each
// change, left to right, the cheapest, ties to the nearest (left first).
std::vector<std::size_t> oracle(const std::vector<std::size_t>& path, const Eigen::MatrixXd& scores,
                                const Eigen::MatrixXd& P, const DecoderNetwork& net) {
  std::vector<std::size_t> out = path;
  const std::size_t n = path.size(), m = net.min_duration;
  std::size_t first = 0;
  for (std::size_t at = 1; at < n; ++at) {
    if (out[at] == out[at - 1]) continue;
    const std::size_t a = out[at - 1], b = out[at];
    std::size_t end = at;
    while (end < n && out[end] == b) ++end;
    const auto allowed = [&](std::size_t j) {
      if (j < first + m && j != at) return false;
      if (j + m > end && j != at) return false;
      for (std::size_t i = std::min(j, at); i < std::max(j, at); ++i) {
        const std::size_t s = i < at ? b : a;  // the state sample i would get
        if (!std::isfinite(scores(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s))))
          return false;
      }
      return true;
    };
    std::size_t best = at;
    double best_cost = expected_wrong(P, first, at, end, a, b);
    for (std::size_t d = 1; d < n; ++d)
      for (const long long j : {static_cast<long long>(at) - static_cast<long long>(d),
                                static_cast<long long>(at + d)}) {
        if (j < 0 || j > static_cast<long long>(n) || !allowed(static_cast<std::size_t>(j)))
          continue;
        const double c = expected_wrong(P, first, static_cast<std::size_t>(j), end, a, b);
        if (c < best_cost - 1e-12) best_cost = c, best = static_cast<std::size_t>(j);
      }
    for (std::size_t i = first; i < end; ++i) out[i] = i < best ? a : b;
    first = best;
    at = best;
  }
  return out;
}

TEST(BoundaryPlacement, EqualsTheCostedOracleOnRandomScores) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::size_t moved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const DecoderNetwork net = chain_network(1 + trial % 4);
    const Eigen::Index n = 20 + trial % 30;
    Eigen::MatrixXd scores(n, 3);
    // Three phases, free / a / b, with noisy evidence so that the changes
    // are uncertain; now and then a sample no state but free can have.
    for (Eigen::Index i = 0; i < n; ++i) {
      const int phase = static_cast<int>(3 * i / n);
      scores(i, 0) = 0.0;
      scores(i, 1) = (phase == 1 ? 1.0 : -0.5) + 1.5 * g(rng);
      scores(i, 2) = (phase == 2 ? 1.5 : -0.5) + 1.5 * g(rng);
      if (trial % 5 == 0 && i % 7 == 3) scores(i, 1 + trial % 2) = std::nan("");
    }
    const std::vector<std::size_t> path = decode_states(scores, net);
    const Eigen::MatrixXd P = state_posteriors(scores, net);
    const std::vector<std::size_t> placed = posterior_median_boundaries(path, scores, P, net);
    EXPECT_EQ(placed, oracle(path, scores, P, net)) << "trial " << trial;
    moved += placed != path;
  }
  EXPECT_GT(moved, 30u);  // the rule is exercised, not only the identity
}

TEST(BoundaryPlacement, AChangeInAStretchThatFitsBothStatesGoesToItsMiddle) {
  // a fits best before 20, b from 40; between, both equally: every change
  // in [20, 40] is as likely, the decoder stays in a (ties go to staying),
  // the posteriors' median is the middle.
  DecoderNetwork net = chain_network(5);
  net.initial = 1;
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(60, 3);
  for (Eigen::Index i = 0; i < 60; ++i) {
    scores(i, 0) = -100.0;
    scores(i, 1) = i < 20 ? 1.0 : i < 40 ? 0.0 : -1.0;
    scores(i, 2) = i < 20 ? -1.0 : i < 40 ? 0.0 : 1.0;
  }
  const std::vector<std::size_t> path = decode_states(scores, net);
  std::size_t decoded = 0;
  while (path[decoded] == 1) ++decoded;
  EXPECT_TRUE(decoded == 20 || decoded == 40) << decoded;  // at an end of the stretch
  const std::vector<std::size_t> placed =
      posterior_median_boundaries(path, scores, state_posteriors(scores, net), net);
  std::size_t change = 0;
  while (placed[change] == 1) ++change;
  EXPECT_NEAR(static_cast<double>(change), 30.0, 1.0);
  for (std::size_t i = change; i < placed.size(); ++i) EXPECT_EQ(placed[i], 2u);
}

TEST(BoundaryPlacement, KeepsTheMinimumDurationAndNeverCrossesAnImpossibleSample) {
  DecoderNetwork net = chain_network(8);
  net.initial = 1;
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(40, 3);
  scores.col(0).setConstant(-100.0);
  // b's evidence is everywhere but at the start, so the median would move
  // the change to the left end; a must keep 8 samples. A change at j then
  // weighs exp(-3 j): P(change at 8) = 1 - exp(-3) = 0.95, the median.
  for (Eigen::Index i = 0; i < 40; ++i) scores(i, 2) = i < 2 ? -5.0 : 3.0;
  std::vector<std::size_t> path(40, 2);
  for (std::size_t i = 0; i < 20; ++i) path[i] = 1;
  const Eigen::MatrixXd P = state_posteriors(scores, net);
  std::vector<std::size_t> placed = posterior_median_boundaries(path, scores, P, net);
  std::size_t change = 0;
  while (placed[change] == 1) ++change;
  EXPECT_EQ(change, 8u);
  // b cannot be at sample 14: the change stops at 15.
  scores(14, 2) = std::nan("");
  placed = posterior_median_boundaries(path, scores, state_posteriors(scores, net), net);
  change = 0;
  while (placed[change] == 1) ++change;
  EXPECT_EQ(change, 15u);
}

TEST(BoundaryPlacement, MismatchedShapesAreRefused) {
  const DecoderNetwork net = chain_network(1);
  const Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(5, 3);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Constant(5, 3, 1.0 / 3.0);
  EXPECT_THROW(posterior_median_boundaries({0, 0, 1, 1}, scores, P, net), std::invalid_argument);
  EXPECT_THROW(posterior_median_boundaries({0, 0, 1, 1, 7}, scores, P, net), std::invalid_argument);
  EXPECT_THROW(
      posterior_median_boundaries({0, 0, 1, 1, 2}, scores, Eigen::MatrixXd::Zero(5, 2), net),
      std::invalid_argument);
  EXPECT_EQ(posterior_median_boundaries({0, 0, 1, 1, 2}, scores, P, net),
            (std::vector<std::size_t>{0, 0, 1, 1, 2}));
}

}  // namespace
}  // namespace contactid
