// The causal score is likelihood_scores' score of the newest sample of its
// trailing window.
#include "contactid/stream/causal_scorer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "contactid/segment/state_scores.hpp"
#include "peg_support.hpp"

namespace contactid::stream {
namespace {

sim::SimResult noisy_insertion() {
  sim::SimConfig c;
  c.position_noise = 5e-5;
  c.orientation_noise = 0.05 * sim::kDeg;
  c.seed = 4;
  return sim::simulate(c);
}

// Offline: the window of W samples ending at i, scored on its own, has one
// window; its last sample's score is the causal score of sample i. The only
// difference allowed is the whitening of the window's older samples, which
// the stream did with the trailing fit of their own time (the covariance
// depends on it only through lever arms).
void expect_trailing_window_scores(const StateModel& state, const FixedValues& fixed,
                                   double tolerance) {
  const auto sim = noisy_insertion();
  const std::vector<PoseMatrix> poses = to_matrices(sim.trajectory);
  const PoseNoise noise{5e-5, 0.05 * sim::kDeg, 0};
  ScoreSettings settings;
  settings.window = 30;
  CausalStateScorer scorer(state, fixed, noise, settings, {settings.window});
  double worst = 0.0;
  std::size_t compared = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const CausalScore causal = scorer.push(poses[i]);
    if (i + 1 < settings.window || i % 7 != 0) continue;  // every 7th: the test stays quick
    const std::span<const PoseMatrix> window(poses.data() + i + 1 - settings.window,
                                             settings.window);
    const double offline = likelihood_scores(state, window, fixed, noise, settings).score.back();
    const double diff = std::abs(causal.score - offline) / std::max(1.0, std::abs(offline));
    worst = std::max(worst, diff);
    ++compared;
    EXPECT_LE(diff, tolerance) << state.name << " sample " << i << ": causal " << causal.score
                               << ", offline " << offline;
  }
  EXPECT_GT(compared, 50u);
  std::cout << state.name << (fixed.values.empty() ? "" : " (globals fixed)")
            << ": largest relative difference " << worst << " over " << compared << " samples\n";
}

FixedValues truth_within_10_micrometres() {
  FixedValues fixed;
  for (const auto& [name, value] : noisy_insertion().truth.parameters) {
    fixed.values[name] = value;
    fixed.covariance[name][name] = 1e-5 * 1e-5;
  }
  return fixed;
}

// c1 with its globals fixed has no unknown but their deviations: every
// sample's covariance is taken at the same values offline and in the
// stream, so the incremental window must give the from-scratch score.
TEST(CausalStateScorer, EqualsLikelihoodScoresOnTheTrailingWindowWhenTheWhiteningAgrees) {
  expect_trailing_window_scores(test::c1_tangent(), truth_within_10_micrometres(), 1e-9);
}

// With fitted unknowns each sample was whitened at the trailing fit of its
// own arrival; the bounds are the measured differences, with margin.
TEST(CausalStateScorer, StaysCloseToLikelihoodScoresWhenUnknownsAreFitted) {
  expect_trailing_window_scores(test::c2_tangent(), truth_within_10_micrometres(),
                                0.03);  // measured: 0.010
  expect_trailing_window_scores(test::c23_tangent(), truth_within_10_micrometres(),
                                0.15);  // measured: 0.069
}

TEST(CausalStateScorer, GivesTheSampleRowsWhitenedInTheStateLayout) {
  const auto sim = noisy_insertion();
  const StateModel state = test::c23_tangent();
  CausalStateScorer scorer(state, {}, PoseNoise{5e-5, 1e-3, 0}, ScoreSettings{});
  CausalScore s;
  for (std::size_t i = 100; i < 140; ++i) s = scorer.push(to_matrix(sim.trajectory.samples[i]));
  ASSERT_TRUE(s.usable);
  EXPECT_EQ(scorer.unknowns(), state_layout(state, 1).names());
  EXPECT_EQ(scorer.global_count() + scorer.local_count(), scorer.unknowns().size());
  EXPECT_EQ(static_cast<std::size_t>(scorer.whitened_A().cols()), scorer.unknowns().size());
  EXPECT_EQ(scorer.whitened_A().rows(), scorer.whitened_b().rows());
  EXPECT_GT(scorer.whitened_A().rows(), 0);
}

}  // namespace
}  // namespace contactid::stream
