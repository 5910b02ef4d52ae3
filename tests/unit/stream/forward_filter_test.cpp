// The causal filter against every state sequence enumerated, and against the
// offline forward-backward where the two must agree.
#include "contactid/stream/forward_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace contactid::stream {
namespace {

DecoderNetwork three_states(std::size_t min_duration) {
  DecoderNetwork net;
  net.states = {"free", "a", "b"};
  // free -> a -> b -> free, and a -> free; b cannot go back to a.
  net.allowed = {{0, 1, 0}, {1, 0, 1}, {1, 0, 0}};
  net.initial = 0;
  net.min_duration = min_duration;
  net.switch_cost = 1.5;
  net.initial_cost = 2.0;  // finite: sequences starting elsewhere count too
  return net;
}

// P(s_t | scores 0..t) by brute force: every sequence of length t + 1 whose
// changes are allowed and whose finished runs last at least min_duration
// (the last run may still be running), weighted by exp(its objective).
std::vector<double> enumerated_filter(const std::vector<std::vector<double>>& scores,
                                      const DecoderNetwork& net, std::size_t t) {
  const std::size_t S = net.states.size(), n = t + 1;
  std::vector<double> weight(S, 0.0);
  std::vector<std::size_t> seq(n, 0);
  for (;;) {
    bool valid = true;
    double objective = seq[0] == net.initial ? 0.0 : -net.initial_cost;
    std::size_t run = 1;
    for (std::size_t i = 0; i < n && valid; ++i) {
      const double own = scores[i][seq[i]];
      objective += net.may_lift_off.empty() || !net.may_lift_off[seq[i]]
                       ? own
                       : std::log(std::exp(own) + std::exp(-net.lift_off_cost));
      if (i == 0) continue;
      if (seq[i] == seq[i - 1]) {
        ++run;
      } else {
        valid = net.allowed[seq[i - 1]][seq[i]] && run >= net.min_duration;
        objective -= net.switch_cost;
        run = 1;
      }
    }
    if (valid) weight[seq[n - 1]] += std::exp(objective);
    std::size_t k = 0;
    while (k < n && ++seq[k] == S) seq[k++] = 0;
    if (k == n) break;
  }
  double total = 0.0;
  for (double w : weight) total += w;
  for (double& w : weight) w /= total;
  return weight;
}

std::vector<std::vector<double>> random_scores(std::size_t n, std::size_t S, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> score(0.0, 2.0);
  std::vector<std::vector<double>> out(n, std::vector<double>(S));
  for (auto& row : out)
    for (double& v : row) v = score(rng);
  return out;
}

TEST(ForwardFilter, EqualsTheEnumeratedPrefixesForMinimumDurationsOneToThree) {
  for (std::size_t m = 1; m <= 3; ++m) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      const DecoderNetwork net = three_states(m);
      const auto scores = random_scores(7, 3, seed);
      ForwardFilter filter(net);
      for (std::size_t t = 0; t < scores.size(); ++t) {
        filter.push(scores[t]);
        const auto expected = enumerated_filter(scores, net, t);
        for (std::size_t s = 0; s < 3; ++s)
          EXPECT_NEAR(filter.posterior()[s], expected[s], 1e-12)
              << "m " << m << " seed " << seed << " t " << t << " s " << s;
      }
    }
  }
}

// The lift-off mixture (a bounce) reaches the streaming filter too.
TEST(ForwardFilter, WithLiftOffEqualsTheEnumeratedPrefixes) {
  DecoderNetwork net = three_states(2);
  net.lift_off_cost = 1.0;
  net.may_lift_off = {0, 1, 1};
  const auto scores = random_scores(7, 3, 31);
  ForwardFilter filter(net);
  for (std::size_t t = 0; t < scores.size(); ++t) {
    filter.push(scores[t]);
    const auto expected = enumerated_filter(scores, net, t);
    for (std::size_t s = 0; s < 3; ++s)
      EXPECT_NEAR(filter.posterior()[s], expected[s], 1e-12) << "t " << t << " s " << s;
  }
}

TEST(ForwardFilter, AtTheLastSampleEqualsTheOfflinePosteriorWhenRunsMayEndAnywhere) {
  // With min_duration 1 the offline end condition (the last run complete)
  // is no condition, so filtering and smoothing agree at the last sample.
  const DecoderNetwork net = three_states(1);
  const auto scores = random_scores(40, 3, 11);
  Eigen::MatrixXd all(40, 3);
  ForwardFilter filter(net);
  for (std::size_t i = 0; i < scores.size(); ++i) {
    for (std::size_t s = 0; s < 3; ++s)
      all(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s)) = scores[i][s];
    filter.push(scores[i]);
    const Eigen::MatrixXd offline =
        state_posteriors(all.topRows(static_cast<Eigen::Index>(i + 1)), net);
    for (std::size_t s = 0; s < 3; ++s)
      EXPECT_NEAR(filter.posterior()[s],
                  offline(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s)), 1e-12)
          << i;
  }
}

TEST(ForwardFilter, HardInitialStateAndMinimumDurationHold) {
  DecoderNetwork net = three_states(4);
  net.initial_cost = std::numeric_limits<double>::infinity();
  ForwardFilter filter(net);
  // "a" is hugely favoured from the start, but the trial starts in free and
  // a run of free lasts 4 samples: a cannot appear before sample 4.
  for (std::size_t i = 0; i < 8; ++i) {
    filter.push(std::vector<double>{0.0, 100.0, -100.0});
    if (i < 4)
      EXPECT_EQ(filter.most_likely(), 0u) << i;
    else
      EXPECT_EQ(filter.most_likely(), 1u) << i;
  }
}

TEST(ForwardFilter, StaysNormalisedOverAMillionSamples) {
  const DecoderNetwork net = three_states(10);
  ForwardFilter filter(net);
  std::mt19937 rng(3);
  std::normal_distribution<double> score(5.0, 20.0);  // large evidence: weights would overflow
  for (int i = 0; i < 1000000; ++i) {
    const std::vector<double> s{0.0, score(rng), score(rng)};
    filter.push(s);
  }
  double total = 0.0;
  for (double p : filter.posterior()) {
    EXPECT_TRUE(std::isfinite(p));
    total += p;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(filter.samples(), 1000000u);
}

}  // namespace
}  // namespace contactid::stream
