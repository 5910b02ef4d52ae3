// State posteriors against a from-scratch oracle: every sequence of states
// enumerated, its decode objective exponentiated, the marginals summed.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contactid/segment/state_decoder.hpp"

namespace contactid {
namespace {

DecoderNetwork network(std::size_t min_duration, double switch_cost, double initial_cost) {
  DecoderNetwork n;
  n.states = {"free", "a", "b"};
  n.allowed = {{0, 1, 0}, {1, 0, 1}, {1, 0, 0}};  // free -> a -> b -> free, a -> free
  n.min_duration = min_duration;
  n.switch_cost = switch_cost;
  n.initial_cost = initial_cost;
  return n;
}

// A sample's emission, worked out here: the score, or for a state that may
// lift off the mixture with a sample that scores 0 at the lift-off's cost.
double emission(double score, const DecoderNetwork& net, std::size_t s) {
  if (net.may_lift_off.empty() || !net.may_lift_off[s]) return score;
  return std::log(std::exp(score) + std::exp(-net.lift_off_cost));
}

// The objective of decode_states for `path`, or -inf when it breaks a rule.
double objective(const std::vector<std::size_t>& path, const Eigen::MatrixXd& scores,
                 const DecoderNetwork& net) {
  const std::size_t n = path.size();
  const std::size_t m = std::min(net.min_duration, n);
  double v = path[0] == net.initial ? 0.0 : -net.initial_cost;
  std::size_t run = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && path[i] != path[i - 1]) {
      if (!net.allowed[path[i - 1]][path[i]] || run < m)
        return -std::numeric_limits<double>::infinity();
      v -= net.switch_cost;
      run = 0;
    }
    ++run;
    v += emission(scores(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(path[i])), net,
                  path[i]);
  }
  return run < m ? -std::numeric_limits<double>::infinity() : v;
}

Eigen::MatrixXd brute_force(const Eigen::MatrixXd& scores, const DecoderNetwork& net) {
  const auto n = static_cast<std::size_t>(scores.rows());
  const std::size_t S = net.states.size();
  Eigen::MatrixXd weight = Eigen::MatrixXd::Zero(scores.rows(), scores.cols());
  std::vector<std::size_t> path(n, 0);
  double total = 0.0;
  for (;;) {
    const double w = std::exp(objective(path, scores, net));
    total += w;
    for (std::size_t i = 0; i < n; ++i)
      weight(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(path[i])) += w;
    std::size_t i = 0;
    while (i < n && ++path[i] == S) path[i++] = 0;
    if (i == n) break;
  }
  return weight / total;
}

Eigen::MatrixXd random_scores(std::size_t n, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> gauss(0.0, 1.5);
  Eigen::MatrixXd s(static_cast<Eigen::Index>(n), 3);
  for (Eigen::Index i = 0; i < s.rows(); ++i)
    for (Eigen::Index j = 0; j < 3; ++j) s(i, j) = gauss(random);
  return s;
}

TEST(StatePosteriors, EqualTheEnumeratedMarginals) {
  for (std::size_t min_duration : {1u, 2u, 3u})
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const Eigen::MatrixXd scores = random_scores(9, seed);
      const DecoderNetwork net = network(min_duration, 1.0, 2.0);
      const Eigen::MatrixXd fast = state_posteriors(scores, net);
      const Eigen::MatrixXd oracle = brute_force(scores, net);
      EXPECT_LT((fast - oracle).cwiseAbs().maxCoeff(), 1e-12)
          << "min_duration " << min_duration << " seed " << seed << "\n"
          << fast << "\n\n"
          << oracle;
    }
}

TEST(StatePosteriors, WithLiftOffEqualTheEnumeratedMarginals) {
  for (std::size_t min_duration : {1u, 3u})
    for (double cost : {0.0, 1.0, 4.0}) {
      const Eigen::MatrixXd scores = random_scores(9, 20 + static_cast<unsigned>(cost));
      DecoderNetwork net = network(min_duration, 1.0, 2.0);
      net.lift_off_cost = cost;
      net.may_lift_off = {0, 1, 1};
      const Eigen::MatrixXd fast = state_posteriors(scores, net);
      EXPECT_LT((fast - brute_force(scores, net)).cwiseAbs().maxCoeff(), 1e-12)
          << "min_duration " << min_duration << " cost " << cost;
      // The mixture is what it adds: without it the marginals differ.
      EXPECT_GT(
          (fast - state_posteriors(scores, network(min_duration, 1.0, 2.0))).cwiseAbs().maxCoeff(),
          1e-3);
    }
}

TEST(StatePosteriors, HardInitialStateAndShortInputs) {
  DecoderNetwork net = network(4, 0.5, std::numeric_limits<double>::infinity());
  const Eigen::MatrixXd scores = random_scores(7, 9);
  EXPECT_LT((state_posteriors(scores, net) - brute_force(scores, net)).cwiseAbs().maxCoeff(),
            1e-12);
  // Shorter than the minimum duration: one run, of the initial state.
  const Eigen::MatrixXd few = random_scores(3, 10);
  const Eigen::MatrixXd p = state_posteriors(few, net);
  for (Eigen::Index i = 0; i < p.rows(); ++i) EXPECT_NEAR(p(i, 0), 1.0, 1e-15);
}

TEST(StatePosteriors, RowsSumToOneAndFollowTheDecodeOnClearEvidence) {
  const std::vector<std::size_t> truth = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 0, 0, 0};
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(truth.size()), 3);
  for (std::size_t i = 0; i < truth.size(); ++i)
    scores(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(truth[i])) = 20.0;
  const DecoderNetwork net = network(2, 5.0, 10.0);
  const Eigen::MatrixXd p = state_posteriors(scores, net);
  EXPECT_EQ(decode_states(scores, net), truth);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    EXPECT_NEAR(p.row(i).sum(), 1.0, 1e-12);
    EXPECT_GT(p(i, static_cast<Eigen::Index>(truth[static_cast<std::size_t>(i)])), 0.999);
  }
  // Long inputs stay finite (log space): 20,000 samples of large scores.
  const Eigen::MatrixXd big = Eigen::MatrixXd::Constant(20000, 3, 300.0);
  const Eigen::MatrixXd pb = state_posteriors(big, net);
  EXPECT_TRUE(pb.allFinite());
  EXPECT_NEAR(pb.row(10000).sum(), 1.0, 1e-9);
}

TEST(StatePosteriors, AmbiguousEvidenceIsShared) {
  // Two states explain the middle equally well; the posterior says so.
  Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(6, 3);
  const DecoderNetwork net = network(1, 0.0, 0.0);
  const Eigen::MatrixXd p = state_posteriors(scores, net);
  EXPECT_LT((p - brute_force(scores, net)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(p.minCoeff(), 0.05);
}

// Beyond the storage limit the forward values are kept at checkpoints only
// and computed again block by block: the same posteriors to the bit, for
// blocks that divide the length and blocks that do not, and still equal to
// the enumeration on a short input.
TEST(StatePosteriors, CheckpointedForwardValuesGiveTheSameResultToTheBit) {
  for (std::size_t min_duration : {1u, 4u, 9u})
    for (std::size_t n : {2u, 17u, 400u, 2501u}) {
      const Eigen::MatrixXd scores = random_scores(n, static_cast<unsigned>(n + min_duration));
      const DecoderNetwork net = network(min_duration, 1.0, 2.0);
      const Eigen::MatrixXd kept = state_posteriors(scores, net);
      const Eigen::MatrixXd checkpointed = state_posteriors(scores, net, 1);
      ASSERT_EQ(kept.rows(), checkpointed.rows());
      EXPECT_TRUE((kept.array() == checkpointed.array()).all())
          << "min_duration " << min_duration << ", " << n << " samples: largest difference "
          << (kept - checkpointed).cwiseAbs().maxCoeff();
    }
  const Eigen::MatrixXd scores = random_scores(9, 3);
  const DecoderNetwork net = network(2, 1.0, 2.0);
  EXPECT_LT((state_posteriors(scores, net, 1) - brute_force(scores, net)).cwiseAbs().maxCoeff(),
            1e-12);
}

// On several threads beta is carried back once over the whole log and each
// block's marginals are taken from its own end: the same posteriors to the
// bit, kept or checkpointed, for lengths the blocks divide and lengths they
// do not, and at 1 kHz's chains (min_duration 200). Below 2,048 samples per
// thread it stays on one.
TEST(StatePosteriors, TheSameToTheBitOnAnyNumberOfThreads) {
  for (std::size_t min_duration : {1u, 9u, 200u})
    for (std::size_t n : {3000u, 4096u, 12345u}) {
      const Eigen::MatrixXd scores = random_scores(n, static_cast<unsigned>(n + min_duration));
      const DecoderNetwork net = network(min_duration, 1.0, 2.0);
      const Eigen::MatrixXd one = state_posteriors(scores, net);
      for (unsigned threads : {2u, 3u})
        for (std::size_t stored : {kPosteriorStoredValues, std::size_t{1}}) {
          const Eigen::MatrixXd many = state_posteriors(scores, net, stored, threads);
          ASSERT_EQ(many.rows(), one.rows());
          EXPECT_TRUE((many.array() == one.array()).all())
              << "min_duration " << min_duration << ", " << n << " samples, " << threads
              << " threads, stored " << stored << ": largest difference "
              << (many - one).cwiseAbs().maxCoeff();
        }
    }
}

}  // namespace
}  // namespace contactid
