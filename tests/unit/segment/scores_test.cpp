// The per-sample evidence: the residual covariance against Monte Carlo, and
// the scores of the true state with the true parameters.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>

#include "contactid/segment/state_rows.hpp"
#include "contactid/segment/state_scores.hpp"
#include "noisy_insertion.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

sim::SimResult simulate_exact() {
  sim::SimConfig c;
  return sim::simulate(c);
}

// The simulator's default insertion at 0.05 mm / 0.05 deg, and that noise.
const PoseNoise kNoise{5e-5, 0.05 * sim::kDeg, 0};

sim::SimResult simulate_noisy() {
  sim::SimConfig c;
  c.position_noise = kNoise.position_std;
  c.orientation_noise = kNoise.orientation_std;
  return sim::simulate(c);
}

TEST(ResidualCovariance, MatchesMonteCarloOfThePoseNoise) {
  const auto sim = simulate_exact();
  const StateModel c23 = test::c23_tangent();
  const PoseMatrix pose = to_matrix(sim.exact.samples[sim.truth.segments[3].first_index + 40]);
  ASSERT_EQ(sim.truth.segments[3].state, "c23");
  const StateRows rows = state_rows(c23, std::span<const PoseMatrix>(&pose, 1));
  // The true unknowns: the globals and this insertion's H2 and P3.
  Eigen::VectorXd y(static_cast<Eigen::Index>(rows.unknowns.size()));
  const auto& ins = sim.truth.insertions[0];
  for (std::size_t j = 0; j < rows.unknowns.size(); ++j) {
    const std::string& u = rows.unknowns[j];
    const auto J = static_cast<Eigen::Index>(j);
    if (u == "c2.x")
      y(J) = ins.near_rim.x();
    else if (u == "c2.y")
      y(J) = ins.near_rim.y();
    else if (u == "c3.x")
      y(J) = ins.far_wall.x();
    else if (u == "c3.y")
      y(J) = ins.far_wall.y();
    else
      y(J) = test::truth(sim, u);
  }
  const PoseNoise noise{5e-5, 0.05 * sim::kDeg, 0};
  const Eigen::MatrixXd C = residual_covariance(c23, pose, y, noise, rows.A.rows());
  ASSERT_EQ(C.rows(), 4);

  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  const int trials = 20000;
  Eigen::MatrixXd empirical = Eigen::MatrixXd::Zero(4, 4);
  for (int k = 0; k < trials; ++k) {
    PoseMatrix noisy = pose;
    const Eigen::Vector3d w(n01(rng), n01(rng), n01(rng));
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(noise.orientation_std * w.norm(), w.normalized()).toRotationMatrix() *
        pose.R();
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(noisy.rotation.data()) = R;
    for (int a = 0; a < 3; ++a) noisy.position[a] += noise.position_std * n01(rng);
    const StateRows r = state_rows(c23, std::span<const PoseMatrix>(&noisy, 1));
    const Eigen::VectorXd e = r.b - r.A * y;
    empirical += e * e.transpose() / trials;
  }
  // 20000 trials: about 1% relative error on the variances.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(empirical(i, i) / C(i, i), 1.0, 0.05) << i;
  // And the correlations, which the whitening's Cholesky factor carries
  // (a correlation's standard error here is below 0.01).
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < i; ++j) {
      const double model = C(i, j) / std::sqrt(C(i, i) * C(j, j));
      const double seen = empirical(i, j) / std::sqrt(empirical(i, i) * empirical(j, j));
      EXPECT_NEAR(seen, model, 0.04) << i << "," << j;
    }
}

TEST(LikelihoodScores, TrueStateWithTrueParametersScoresNearTheMaximum) {
  const auto sim = simulate_noisy();
  const auto poses = to_matrices(sim.trajectory);
  const PoseNoise noise = kNoise;
  FixedValues globals;
  for (const auto& [name, v] : sim.truth.parameters) globals.values[name] = v;
  const ScoreSettings settings;
  struct Case {
    StateModel state;
    std::string label;
    double rows;
  };
  const std::vector<Case> cases = {{test::c1_tangent(), "c1", 1.0},
                                   {test::c2_tangent(), "c2", 2.0},
                                   {test::c23_tangent(), "c23", 4.0}};
  for (const auto& [state, label, rows] : cases) {
    const auto scores = likelihood_scores(state, poses, globals, noise, settings);
    double inside = 0.0, outside = 0.0;
    std::size_t n_in = 0, n_out = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (sim.trajectory.labels[i] == label) {
        inside += scores.score[i];
        ++n_in;
      } else {
        outside += scores.score[i];
        ++n_out;
      }
    }
    // In the state: log kappa - (1 - 1/kappa^2) E[e^2] / 2 per row, E[e^2] ~ 1.
    const double kappa = settings.outlier_scale;
    const double expected = rows * (std::log(kappa) - 0.5 * (1.0 - 1.0 / (kappa * kappa)));
    EXPECT_NEAR(inside / n_in, expected, 0.25 * rows) << label;
    EXPECT_LT(outside / n_out, 0.0) << label;
  }
}

TEST(LikelihoodScores, WindowsOfExcludedSamplesOnlyDetermineNothing) {
  // A burst of outliers longer than the window (the screening excludes a
  // whole stretch of an exact log at 500 Hz): those windows have no rows.
  // They once handed an empty factor to the SVD, which read before its
  // first singular value and crashed now and then.
  const auto sim = simulate_noisy();
  auto poses = to_matrices(sim.trajectory);
  const std::size_t first = sim.truth.segments[1].first_index + 20;
  ASSERT_EQ(sim.truth.segments[1].state, "c1");
  for (std::size_t i = first; i < first + 100; ++i) poses[i].excluded = true;
  const PoseNoise noise = kNoise;
  ScoreSettings settings;
  const StateScores scores = likelihood_scores(test::c1_tangent(), poses, {}, noise, settings);
  ASSERT_EQ(scores.score.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_TRUE(std::isfinite(scores.score[i])) << i;
  // A sample in the middle of the burst: its window holds no row at all.
  const std::size_t middle = first + 50;
  EXPECT_FALSE(scores.windows.accepted[middle]);
  EXPECT_FALSE(std::isfinite(scores.windows.residual_std[middle]));
}

TEST(PaperScores, ExactDataPassTheAcceptanceInTheirOwnPhase) {
  const auto sim = simulate_exact();
  const auto poses = to_matrices(sim.exact);
  const StateModel c2 = test::c2_tangent();
  const auto scores = paper_scores(c2, poses, ScoreSettings{});
  const auto& seg = sim.truth.segments[2];
  ASSERT_EQ(seg.state, "c2");
  for (std::size_t i = seg.first_index + 15; i + 15 <= seg.last_index; ++i) {
    EXPECT_NEAR(scores.windows.r2[i], 1.0, 1e-9) << i;
    EXPECT_TRUE(scores.windows.accepted[i]) << i;
  }
}

TEST(AlignedWindow, StartsWhereTheAlignmentSays) {
  EXPECT_EQ(aligned_window_start(50, 100, 30, WindowAlignment::centered), 35u);
  EXPECT_EQ(aligned_window_start(50, 100, 30, WindowAlignment::trailing), 21u);
  EXPECT_EQ(aligned_window_start(50, 100, 30, WindowAlignment::leading), 50u);
  EXPECT_EQ(aligned_window_start(2, 100, 30, WindowAlignment::centered), 0u);
  EXPECT_EQ(aligned_window_start(99, 100, 30, WindowAlignment::leading), 70u);
}

// The loop's start scores every proposal of a state on rows built once
// (pose_rows_for_scoring); that must change nothing, to the bit: every
// state, globals fitted, fixed, and fixed with a covariance (prior rows),
// with excluded samples (no rows) in the log.
TEST(LikelihoodScores, PrecomputedPoseRowsGiveTheSameScoresToTheBit) {
  const auto sim = simulate_noisy();
  auto poses = to_matrices(sim.trajectory);
  for (std::size_t i = 200; i < 210; ++i) poses[i].excluded = true;
  const PoseNoise noise = kNoise;
  FixedValues fixed, with_covariance;
  for (const auto& [name, v] : sim.truth.parameters) {
    fixed.values[name] = v + 1e-4;
    with_covariance.values[name] = v;
    with_covariance.covariance[name][name] = 1e-8;
  }
  ScoreSettings settings;
  settings.window_stride = 3;
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
    return true;
  };
  for (const StateModel& state :
       {test::c1_tangent(), test::c2_tangent(), test::c3_tangent(), test::c23_tangent()}) {
    const PoseRowsForScoring rows = pose_rows_for_scoring(state, poses);
    for (const FixedValues* values :
         {&fixed, &with_covariance, static_cast<FixedValues*>(nullptr)}) {
      const FixedValues none;
      const FixedValues& v = values ? *values : none;
      const StateScores direct = likelihood_scores(state, poses, v, noise, settings);
      const StateScores reused = likelihood_scores(state, poses, v, noise, settings, &rows);
      EXPECT_TRUE(same(direct.score, reused.score)) << state.name;
      EXPECT_TRUE(same(direct.windows.r2, reused.windows.r2)) << state.name;
      EXPECT_TRUE(same(direct.windows.condition, reused.windows.condition)) << state.name;
      EXPECT_TRUE(same(direct.windows.residual_std, reused.windows.residual_std)) << state.name;
    }
  }
  const PoseRowsForScoring short_rows =
      pose_rows_for_scoring(test::c1_tangent(), std::span<const PoseMatrix>(poses).first(50));
  EXPECT_THROW(likelihood_scores(test::c1_tangent(), poses, fixed, noise, settings, &short_rows),
               std::invalid_argument);
}

// The loop's start and rounds reuse each state's unweighted window fits
// (ReferenceFits) for other values of the same fixed unknowns: built for
// other values, for the values themselves, or replaced because it was of
// other fixed unknowns, the scores must be the ones without it, to the bit.
TEST(LikelihoodScores, ReusedReferenceFitsGiveTheSameScoresToTheBit) {
  const auto sim = simulate_noisy();
  auto poses = to_matrices(sim.trajectory);
  for (std::size_t i = 200; i < 210; ++i) poses[i].excluded = true;
  ScoreSettings settings;
  settings.window_stride = 3;
  for (const StateModel& state :
       {test::c1_tangent(), test::c2_tangent(), test::c3_tangent(), test::c23_tangent()}) {
    FixedValues truth, off, first_only;
    for (const std::string& g : state.global_parameters()) {
      truth.values[g] = test::truth(sim, g);
      off.values[g] = test::truth(sim, g) + 2e-4;
    }
    first_only.values[state.global_parameters().front()] =
        truth.values[state.global_parameters().front()];
    const StateScores direct = likelihood_scores(state, poses, truth, kNoise, settings);
    const StateRows rows = state_rows(state, poses);
    ReferenceFits of_other_values = reference_fits(rows, off, settings);
    ReferenceFits of_other_unknowns = reference_fits(rows, first_only, settings);
    const StateScores reused =
        likelihood_scores(state, poses, truth, kNoise, settings, nullptr, &of_other_values);
    EXPECT_TRUE(reused.score == direct.score) << state.name;
    // It is read, not computed again: fits moved by 1 mm move c2's and c23's
    // scores. (c1's and c3's do not depend on where their window constants
    // are fitted: moving them changed no bit.)
    ReferenceFits moved = of_other_values;
    for (Eigen::MatrixXd& X : moved.solutions) X.col(0).array() += 1e-3;
    const StateScores from_moved =
        likelihood_scores(state, poses, truth, kNoise, settings, nullptr, &moved);
    if (state.name == "c2" || state.name == "c23") {
      EXPECT_FALSE(from_moved.score == direct.score) << state.name;
    }
    if (state.global_parameters().size() > 1) {
      const StateScores replaced =
          likelihood_scores(state, poses, truth, kNoise, settings, nullptr, &of_other_unknowns);
      EXPECT_TRUE(replaced.score == direct.score) << state.name;
      EXPECT_TRUE(of_other_unknowns.fixed_columns == of_other_values.fixed_columns) << state.name;
    }
    // A log of another length: computed afresh, the same scores.
    const std::span<const PoseMatrix> part = std::span<const PoseMatrix>(poses).first(300);
    const StateScores part_direct = likelihood_scores(state, part, truth, kNoise, settings);
    EXPECT_TRUE(
        likelihood_scores(state, part, truth, kNoise, settings, nullptr, &of_other_values).score ==
        part_direct.score)
        << state.name;
    EXPECT_EQ(of_other_values.samples, 300u);
  }
}

// The whitened window fits and R^2 by a moving window (the default) against
// each window fitted from its own rows (the reference,
// ScoreSettings::incremental_windows false): every state, globals fitted,
// fixed, and fixed with a covariance (prior rows), strides 1 and 3,
// excluded samples in the log, three logs. The two are the same least
// squares in another order of operations, so they agree to rounding:
// scores, R^2, residual std and condition numbers to 1e-9 relative with
// globals held fixed (the loop's rounds), and the acceptance the same. With
// every unknown free the windows' condition numbers reach 1.6e7 (c1) and
// 4e4 (c23), and the rounding moves scores by up to 3.6e-8 relative
// (measured): 1e-7 there.
TEST(LikelihoodScores, TheMovingWindowFitsAreTheFromScratchFitsToRounding) {
  auto expect_close = [](const std::vector<double>& got, const std::vector<double>& want,
                         const std::string& what, double tolerance) {
    ASSERT_EQ(got.size(), want.size()) << what;
    double worst = 0.0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      if (std::isnan(want[i])) {
        EXPECT_TRUE(std::isnan(got[i])) << what << " sample " << i;
        continue;
      }
      if (std::isinf(want[i])) {
        EXPECT_EQ(got[i], want[i]) << what << " sample " << i;
        continue;
      }
      worst = std::max(worst, std::abs(got[i] - want[i]) / std::max(1.0, std::abs(want[i])));
    }
    EXPECT_LT(worst, tolerance) << what;
  };
  std::size_t compared = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const auto sim = sim::simulate(test::noisy_insertion(seed, seed == 3 ? 3 : 1));
    auto poses = to_matrices(sim.trajectory);
    for (std::size_t i = 200; i < 210; ++i) poses[i].excluded = true;
    FixedValues fixed, with_covariance;
    for (const auto& [name, v] : sim.truth.parameters) {
      fixed.values[name] = v + 1e-4;
      with_covariance.values[name] = v;
      with_covariance.covariance[name][name] = 1e-8;
    }
    for (const std::size_t stride : {1u, 3u})
      for (const StateModel& state :
           {test::c1_tangent(), test::c2_tangent(), test::c3_tangent(), test::c23_tangent()})
        for (const FixedValues* values :
             {&fixed, &with_covariance, static_cast<FixedValues*>(nullptr)}) {
          const FixedValues none;
          const FixedValues& v = values ? *values : none;
          ScoreSettings settings;
          settings.window_stride = stride;
          ASSERT_TRUE(settings.incremental_windows);  // the default
          const StateScores moving = likelihood_scores(state, poses, v, kNoise, settings);
          settings.incremental_windows = false;
          const StateScores scratch = likelihood_scores(state, poses, v, kNoise, settings);
          const std::string what = "seed " + std::to_string(seed) + " " + state.name + " stride " +
                                   std::to_string(stride) +
                                   (values == &fixed             ? " fixed"
                                    : values == &with_covariance ? " fixed with covariance"
                                                                 : " fitted");
          const double tolerance = values ? 1e-9 : 1e-7;
          expect_close(moving.score, scratch.score, what + ": score", tolerance);
          expect_close(moving.windows.r2, scratch.windows.r2, what + ": R^2", tolerance);
          expect_close(moving.windows.residual_std, scratch.windows.residual_std,
                       what + ": residual std", tolerance);
          std::vector<double> relative_moving, relative_scratch;
          for (std::size_t i = 0; i < poses.size(); ++i) {
            const double c = scratch.windows.condition[i];
            relative_scratch.push_back(std::isfinite(c) ? 1.0 : c);
            relative_moving.push_back(std::isfinite(c) ? moving.windows.condition[i] / c
                                                       : moving.windows.condition[i]);
          }
          expect_close(relative_moving, relative_scratch, what + ": condition", tolerance);
          EXPECT_EQ(moving.windows.accepted, scratch.windows.accepted) << what;
          ++compared;
        }
  }
  EXPECT_EQ(compared, 72u);
}

// The loop's start reads the scores alone: without the diagnostics they are
// the same to rounding (the window's estimate by the pivoted QR instead of
// back substitution), and the diagnostics are left unset.
TEST(LikelihoodScores, ScoresWithoutDiagnosticsAreTheSameScores) {
  const auto sim = sim::simulate(test::noisy_insertion(2, 3));
  const auto poses = to_matrices(sim.trajectory);
  FixedValues fixed;
  for (const auto& [name, v] : sim.truth.parameters) fixed.values[name] = v + 1e-4;
  for (const StateModel& state : {test::c1_tangent(), test::c23_tangent()}) {
    ScoreSettings settings;
    const StateScores full = likelihood_scores(state, poses, fixed, kNoise, settings);
    settings.window_diagnostics = false;
    const StateScores bare = likelihood_scores(state, poses, fixed, kNoise, settings);
    ASSERT_EQ(bare.score.size(), full.score.size());
    for (std::size_t i = 0; i < full.score.size(); ++i) {
      EXPECT_NEAR(bare.score[i], full.score[i], 1e-9 * std::max(1.0, std::abs(full.score[i])))
          << state.name << " sample " << i;
      EXPECT_TRUE(std::isnan(bare.windows.r2[i]) && std::isnan(bare.windows.condition[i]) &&
                  std::isnan(bare.windows.residual_std[i]) && !bare.windows.accepted[i])
          << state.name << " sample " << i;
      EXPECT_TRUE(std::isfinite(full.windows.condition[i])) << state.name << " sample " << i;
    }
  }
}

}  // namespace
}  // namespace contactid
