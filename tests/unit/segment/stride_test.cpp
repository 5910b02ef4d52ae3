// The window stride of the likelihood scores (issues 5 and 10): stride 1 is
// the computation over every window start (to rounding); a longer stride covers
// every sample and, on a high-rate log, segments and estimates as stride 1.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <set>

#include "build_budget.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/segmentation.hpp"
#include "contactid/segment/state_rows.hpp"
#include "contactid/segment/state_scores.hpp"
#include "contactid/task/sample_durations.hpp"
#include "noisy_insertion.hpp"
#include "peg_support.hpp"
#include "window_reference.hpp"

namespace contactid {
namespace {

sim::SimConfig noisy(std::uint64_t seed) { return test::noisy_insertion(seed); }

const PoseNoise kNoise{5e-5, 0.05 * sim::kDeg, 0};

// The likelihood score with every window start fitted, written out again
// from its definition (state_scores.hpp) for a state with nothing held
// fixed and every sample usable: reference fits, whitening by the row
// covariance at the centred window's reference, whitened fits, and each
// sample scored under the best-fitting window that contains it.
std::vector<double> every_window_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                                        const ScoreSettings& settings) {
  const std::size_t n = poses.size(), W = std::min(settings.window, n), starts = n - W + 1;
  const StateRows rows = state_rows(state, poses);
  auto window_rows = [&](std::size_t j) {
    return std::pair<Eigen::Index, Eigen::Index>{rows.offset[j],
                                                 rows.offset[j + W] - rows.offset[j]};
  };
  std::vector<Eigen::VectorXd> reference;
  for (std::size_t j = 0; j < starts; ++j) {
    const auto [r0, m] = window_rows(j);
    reference.push_back(test::scratch_fit(rows.A.middleRows(r0, m), rows.b.segment(r0, m)).x);
  }
  Eigen::MatrixXd Aw = rows.A;
  Eigen::VectorXd bw = rows.b;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index r0 = rows.offset[i], m = rows.rows_of(i);
    const Eigen::VectorXd& y = reference[aligned_window_start(i, n, W, WindowAlignment::centered)];
    Eigen::LLT<Eigen::MatrixXd> llt;
    llt.compute(residual_covariance(state, poses[i], y, kNoise, m));
    EXPECT_EQ(llt.info(), Eigen::Success) << i;
    Aw.middleRows(r0, m) = llt.matrixL().solve(rows.A.middleRows(r0, m));
    bw.segment(r0, m) = llt.matrixL().solve(rows.b.segment(r0, m));
  }
  std::vector<test::ScratchFit> fits;
  std::vector<double> per_dof, inflation;
  for (std::size_t j = 0; j < starts; ++j) {
    const auto [r0, m] = window_rows(j);
    fits.push_back(test::scratch_fit(Aw.middleRows(r0, m), bw.segment(r0, m)));
    const double used = static_cast<double>(m), dof = used - static_cast<double>(fits[j].rank);
    per_dof.push_back(fits[j].chi2 / dof);
    inflation.push_back(used / dof);
  }
  const double log_kappa = std::log(settings.outlier_scale);
  const double shrink = 1.0 - 1.0 / (settings.outlier_scale * settings.outlier_scale);
  std::vector<double> scores(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t best = i + 1 >= W ? i + 1 - W : 0;
    for (std::size_t j = best; j <= std::min(i, starts - 1); ++j)
      if (per_dof[j] < per_dof[best]) best = j;
    const Eigen::Index r0 = rows.offset[i], m = rows.rows_of(i);
    const Eigen::VectorXd e = bw.segment(r0, m) - Aw.middleRows(r0, m) * fits[best].x;
    for (Eigen::Index r = 0; r < m; ++r)
      scores[i] +=
          log_kappa - 0.5 * shrink * std::min(e(r) * e(r) * inflation[best], settings.residual_cap);
  }
  return scores;
}

// The fits are the moving window's (state_scores.hpp), the reference's each
// window's own: the same least squares, so equal to rounding. With every
// unknown free (as here) the windows' condition numbers reach 1e7 and the
// rounding moves scores by up to ~1e-8 (LikelihoodScores.TheMovingWindowFits...).
TEST(WindowStride, StrideOneIsTheComputationOverEveryWindow) {
  const auto sim = sim::simulate(noisy(3));
  const auto poses = to_matrices(sim.trajectory);
  ScoreSettings settings;
  settings.window_stride = 1;
  for (const StateModel& state : {test::c1_tangent(), test::c23_tangent()}) {
    const std::vector<double> expected = every_window_scores(state, poses, settings);
    const StateScores got = likelihood_scores(state, poses, {}, kNoise, settings);
    ASSERT_EQ(got.score.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      ASSERT_NEAR(got.score[i], expected[i], 1e-7 * std::max(1.0, std::abs(expected[i])))
          << state.name << " sample " << i;
    // The default settings are stride 1.
    EXPECT_EQ(likelihood_scores(state, poses, {}, kNoise, ScoreSettings{}).score, got.score);
  }
}

TEST(WindowStride, EverySampleIsInAFittedWindow) {
  // 517 samples of c1 with a window of 30: the last start, 487, is not a
  // multiple of 7, 20 or 30; 45 is longer than the window and taken as it.
  sim::SimConfig c = noisy(5);
  c.rate = 200.0;  // 600 samples of c1
  const auto sim = sim::simulate(c);
  const auto phases = test::phase_poses(sim.trajectory, sim, "c1");
  ASSERT_FALSE(phases.empty());
  ASSERT_GE(phases[0].size(), 517u);
  const std::vector<PoseMatrix> poses(phases[0].begin(), phases[0].begin() + 517);
  const StateModel c1 = test::c1_tangent();
  ScoreSettings settings;
  // Below this a sample was scored without a window (or capped at every row).
  const double worst =
      std::log(settings.outlier_scale) -
      0.5 * (1.0 - 1.0 / (settings.outlier_scale * settings.outlier_scale)) * settings.residual_cap;
  const StateScores every = likelihood_scores(c1, poses, {}, kNoise, settings);
  for (std::size_t stride : {7u, 20u, 30u, 45u}) {
    settings.window_stride = stride;
    const StateScores s = likelihood_scores(c1, poses, {}, kNoise, settings);
    ASSERT_EQ(s.score.size(), poses.size());
    double mean_gap = 0.0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      ASSERT_TRUE(std::isfinite(s.score[i])) << stride << " " << i;
      EXPECT_GT(s.score[i], worst) << "stride " << stride << ", sample " << i;
      EXPECT_TRUE(std::isfinite(s.windows.residual_std[i])) << stride << " " << i;
      mean_gap += std::abs(s.score[i] - every.score[i]) / static_cast<double>(poses.size());
    }
    // In the state throughout: fewer windows to choose from cost a little.
    EXPECT_LT(mean_gap, 0.2) << stride;
    // The last samples are only in the last window, which is always fitted.
    EXPECT_NEAR(s.score.back(), every.score.back(), 0.2) << stride;
  }
}

// A 0.6 s window at 500 Hz (300 samples), fitted at every start and at every
// 10th (the default stride of that window), on the default noisy insertion
// (about 13 s for the two runs). 1 kHz with its 600-sample window is the same
// comparison at about three times the cost (stride 1 alone took 29 s from
// the command line), too slow for the suite. On a log half as long the
// phases are so short that the one boundary sample the strides disagreed on
// moved the estimates by 0.15 std (seed 1). The sanitizer pass exercises the
// stride through the tests above; this bar is the release pass's.
TEST(WindowStride, DefaultStrideSegmentsAndEstimatesAsEveryWindow) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "statistical bar: release pass only";
  sim::SimConfig c = noisy(1);
  c.rate = 500.0;
  const auto sim = sim::simulate(c);
  const std::vector<std::vector<PoseMatrix>> poses = {to_matrices(sim.trajectory)};
  TaskConfig task = test::example_task();
  task.segmentation.window_seconds = 0.6;
  task.segmentation = at_sample_period(task.segmentation, common_sample_period({sim.trajectory}));
  ASSERT_EQ(task.segmentation.window, 300u);
  EstimationOptions est = estimation_options(task);
  est.window = 0;
  const SegmentationSetup strided = segmentation_setup(task, test::task_states(task), est);
  EXPECT_EQ(strided.scores.window_stride, 10u);  // the default, plumbed from the task
  SegmentationSetup every = strided;
  every.scores.window_stride = 1;
  const SegmentationOutcome a = segment_and_estimate(every, poses);
  const SegmentationOutcome b = segment_and_estimate(strided, poses);
  ASSERT_EQ(a.states[0].size(), b.states[0].size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.states[0].size(); ++i) same += a.states[0][i] == b.states[0][i];
  EXPECT_GE(static_cast<double>(same) / static_cast<double>(a.states[0].size()), 0.995);
  ASSERT_EQ(a.estimate.parameters.size(), sim.truth.parameters.size());
  for (const auto& [name, p] : a.estimate.parameters) {
    const auto it = b.estimate.parameters.find(name);
    ASSERT_NE(it, b.estimate.parameters.end()) << name;
    EXPECT_LT(std::abs(it->second.value - p.value), 0.1 * p.std) << name;
  }
}

TEST(WindowStride, TheTaskDefaultFollowsTheWindow) {
  SegmentationSettings s;
  EXPECT_EQ(window_stride_of(s), 1u);  // the paper's 30 samples: every start
  s.window = 44;
  EXPECT_EQ(window_stride_of(s), 1u);
  s.window = 45;
  EXPECT_EQ(window_stride_of(s), 2u);
  s.window = 600;
  EXPECT_EQ(window_stride_of(s), 20u);
  s.window = 2;
  EXPECT_EQ(window_stride_of(s), 1u);
  s.window_stride = 3;
  EXPECT_EQ(window_stride_of(s), 2u);  // never past the window
  s.window = 40;
  EXPECT_EQ(window_stride_of(s), 3u);
  TaskConfig task = test::example_task();
  task.segmentation.window = 600;
  EXPECT_EQ(segmentation_setup(task, {}, {}).scores.window_stride, 20u);
  task.segmentation.window_stride = 1;
  EXPECT_EQ(segmentation_setup(task, {}, {}).scores.window_stride, 1u);
}

}  // namespace
}  // namespace contactid
