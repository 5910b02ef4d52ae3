// The streaming fast path (issue 5's latency work) against the path it
// replaced, kept as an oracle in reference_stream.hpp: the same rows and
// covariances, the same fits, and over a few hundred samples of noisy
// insertions the same scores, posteriors, decisions and estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/state_rows.hpp"
#include "contactid/stream/certified_fit.hpp"
#include "peg_row_stream.hpp"
#include "peg_support.hpp"
#include "reference_stream.hpp"

namespace contactid::stream {
namespace {

using test::example_task;

constexpr double kTolerance = 1e-12;  // relative, as issue 5's brief asks

double relative(double a, double b) {
  if (a == b) return 0.0;  // also equal infinities
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}

// Largest relative difference of two matrices, by the larger magnitude of
// the pair (a matrix-wide scale would hide differences in small entries).
double worst_relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) worst = std::max(worst, relative(a(i, j), b(i, j)));
  return worst;
}

std::vector<StateModel> network_states() { return test::task_states(example_task()); }

// Every contact state, at the poses of a noisy insertion, y away from zero
// so that the dA y part of the covariance counts.
TEST(StreamFastPath, RowsAndCovarianceEqualTheSevenSystemBuilds) {
  const std::vector<PoseMatrix> poses = test::simulated_log(2, 1);
  const PoseNoise noise{5e-5, 0.05 * sim::kDeg, 0};
  std::size_t compared = 0, valid = 0;
  for (const StateModel& state : network_states()) {
    if (state.contacts.empty()) continue;
    const Eigen::Index n = static_cast<Eigen::Index>(state_layout(state, 1).names().size());
    const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(n, 0.01, 0.05);
    for (std::size_t i = 0; i < poses.size(); i += 3) {
      const PoseSensitiveRows fast = contactid::pose_sensitive_rows(state, poses[i]);
      const PoseSensitiveRows old = reference::pose_sensitive_rows(state, poses[i]);
      ASSERT_EQ(fast.valid, old.valid) << state.name << " sample " << i;
      ASSERT_EQ(fast.rows.A, old.rows.A) << state.name << " sample " << i;
      ASSERT_EQ(fast.rows.b, old.rows.b);
      ASSERT_EQ(fast.rows.Z, old.rows.Z);
      ASSERT_EQ(fast.rows.row_kind, old.rows.row_kind);
      ASSERT_EQ(fast.rows.row_sample, old.rows.row_sample);
      ASSERT_EQ(fast.rows.unknowns, old.rows.unknowns);
      if (old.valid) {
        ++valid;
        for (std::size_t k = 0; k < 6; ++k) {
          EXPECT_EQ(fast.dA[k], old.dA[k]) << state.name << " sample " << i << " axis " << k;
          EXPECT_EQ(fast.db[k], old.db[k]);
        }
      }
      const Eigen::Index m = old.rows.rows();
      const Eigen::MatrixXd C = contactid::residual_covariance(state, poses[i], y, noise, m);
      const Eigen::MatrixXd C_old = reference::residual_covariance(state, poses[i], y, noise, m);
      EXPECT_LE(worst_relative(C, C_old), kTolerance) << state.name << " sample " << i;
      ++compared;
    }
  }
  EXPECT_GT(compared, 300u);
  EXPECT_GT(valid, 200u);
}

// Factors of random rows whose columns are scaled over many decades, some
// exactly dependent: both of fit_window's branches and the band between.
TEST(StreamFastPath, CertifiedFitEqualsFitWindow) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  int fast = 0, pivoted = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Eigen::Index k = 1 + trial % 8;
    const Eigen::Index rows = k + trial % 5;
    Eigen::MatrixXd A(rows, k);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < k; ++j) A(i, j) = normal(rng);
    // Near-dependence of growing strength: column 0 moves onto column 1.
    if (k > 1) {
      const double eps = std::pow(10.0, -static_cast<double>(trial % 16));
      A.col(0) = A.col(1) + eps * A.col(0);
    }
    if (trial % 13 == 0 && k > 2) A.col(2) = 3.0 * A.col(1);  // exactly dependent
    for (Eigen::Index j = 0; j < k; ++j) A.col(j) *= std::pow(10.0, (j % 3) * 2.0 - 2.0);
    Eigen::VectorXd b(rows);
    for (Eigen::Index i = 0; i < rows; ++i) b(i) = normal(rng);
    window::RowFactor factor(k);
    factor.add_rows(A, b, {});
    const window::WindowFit expected = window::fit_window(factor);
    const window::WindowFit got = certified_fit(factor);
    ASSERT_EQ(got.rank, expected.rank) << "trial " << trial;
    ASSERT_EQ(got.x.size(), expected.x.size());
    for (Eigen::Index j = 0; j < got.x.size(); ++j) EXPECT_EQ(got.x(j), expected.x(j));
    EXPECT_EQ(got.chi2, expected.chi2);
    (expected.rank == k && expected.condition * window::kRankThreshold < 1.0 ? fast : pivoted)++;
  }
  EXPECT_GT(fast, 100);
  EXPECT_GT(pivoted, 100);
}

// The whole engine: four contact states sharing contacts, globals free and
// held at values with their covariance.
void expect_engine_equals_reference(bool globals_fixed) {
  const std::vector<PoseMatrix> poses = test::simulated_log(3, 2);
  StreamSetup setup = stream_setup(example_task(), network_states());
  setup.noise = PoseNoise{5e-5, 0.05 * sim::kDeg, 0};
  if (globals_fixed) test::hold_peg_at_truth(setup.fixed);
  setup.fixed.resize(setup.states.size());
  reference::Engine oracle(setup);
  StreamEngine engine(std::move(setup));
  const std::size_t samples = std::min<std::size_t>(poses.size(), 700);
  ASSERT_GE(samples, 300u);
  double worst_posterior = 0.0, worst_estimate = 0.0;
  std::size_t with_estimates = 0;
  std::set<std::size_t> states_seen;
  for (std::size_t i = 0; i < samples; ++i) {
    const std::size_t expected_state = oracle.push(poses[i]);
    const StreamStep& step = engine.push(poses[i]);
    ASSERT_EQ(step.state, expected_state) << "sample " << i;
    states_seen.insert(step.state);
    ASSERT_EQ(step.posterior.size(), oracle.posterior().size());
    for (std::size_t s = 0; s < step.posterior.size(); ++s)
      worst_posterior =
          std::max(worst_posterior, relative(step.posterior[s], oracle.posterior()[s]));
    const auto expected = oracle.estimates();
    const auto got = engine.estimates();
    ASSERT_EQ(got.size(), expected.size()) << "sample " << i;
    for (const auto& [name, e] : expected) {
      const auto it = got.find(name);
      ASSERT_NE(it, got.end()) << name;
      EXPECT_EQ(it->second.source, e.source) << name << " sample " << i;
      worst_estimate = std::max(
          {worst_estimate, relative(it->second.value, e.value), relative(it->second.std, e.std)});
    }
    with_estimates += expected.empty() ? 0 : 1;
  }
  EXPECT_LE(worst_posterior, kTolerance);
  EXPECT_LE(worst_estimate, kTolerance);
  EXPECT_GE(states_seen.size(), 3u);  // the run went through contact states
  EXPECT_GT(with_estimates, samples / 2);
  std::cout << (globals_fixed ? "globals fixed" : "all fitted") << ": " << samples
            << " samples, largest relative difference: posteriors " << worst_posterior
            << ", estimates " << worst_estimate << "\n";
}

TEST(StreamFastPath, EngineEqualsTheReferencePathAllFitted) {
  expect_engine_equals_reference(false);
}

TEST(StreamFastPath, EngineEqualsTheReferencePathGlobalsFixed) {
  expect_engine_equals_reference(true);
}

}  // namespace
}  // namespace contactid::stream
