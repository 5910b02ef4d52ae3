// The task network's Viterbi decoder against sequences worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>

#include "contactid/segment/state_decoder.hpp"

namespace contactid {
namespace {

// free -> a -> b -> free; b -> a is not allowed.
DecoderNetwork chain(std::size_t min_duration, double switch_cost) {
  DecoderNetwork n;
  n.states = {"free", "a", "b"};
  n.allowed = {{0, 1, 0}, {1, 0, 1}, {1, 0, 0}};
  n.min_duration = min_duration;
  n.switch_cost = switch_cost;
  n.initial_cost = 1e9;
  return n;
}

Eigen::MatrixXd scores_favouring(const std::vector<std::size_t>& best, double margin) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(best.size()), 3);
  for (std::size_t i = 0; i < best.size(); ++i)
    s(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(best[i])) = margin;
  return s;
}

TEST(Decoder, FollowsClearEvidence) {
  const std::vector<std::size_t> truth = {0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 0, 0};
  EXPECT_EQ(decode_states(scores_favouring(truth, 10.0), chain(1, 1.0)), truth);
}

TEST(Decoder, ShortBlipCostsMoreThanItExplains) {
  // One sample favouring b by 1.5 inside a run of a, with b -> a allowed, so
  // only the switch cost decides: a -> b -> a is two changes, worth taking
  // at 0.5 each (1 < 1.5) and not at 1 each (2 > 1.5).
  const std::vector<std::size_t> truth = {0, 1, 1, 1, 2, 1, 1, 1};
  DecoderNetwork net = chain(1, 1.0);
  net.allowed[2][1] = 1;
  auto out = decode_states(scores_favouring(truth, 1.5), net);
  EXPECT_EQ(out, (std::vector<std::size_t>{0, 1, 1, 1, 1, 1, 1, 1}));
  net.switch_cost = 0.5;
  out = decode_states(scores_favouring(truth, 1.5), net);
  EXPECT_EQ(out, truth);
}

// A contact touched, lost for two samples (a bounce) and held: with the
// minimum duration longer than the touch, the run can only start at the
// touch by taking the bounce in. Without lift-off that costs the bounce's
// bad scores and the run starts after it; with it, the touch is the start.
TEST(Decoder, LiftOffLetsARunStartBeforeABounce) {
  const Eigen::Index n = 40;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n, 3);
  s.col(2).setConstant(-100.0);  // never b
  for (Eigen::Index i = 0; i < n; ++i) s(i, 1) = i < 10 ? -30.0 : 3.0;
  s(15, 1) = s(16, 1) = -30.0;  // the bounce: a does not fit, free does
  DecoderNetwork net = chain(10, 50.0);
  std::vector<std::size_t> path = decode_states(s, net);
  EXPECT_EQ(std::find(path.begin(), path.end(), 1u) - path.begin(), 17);
  net.lift_off_cost = 5.0;
  net.may_lift_off = {0, 1, 1};
  path = decode_states(s, net);
  EXPECT_EQ(std::find(path.begin(), path.end(), 1u) - path.begin(), 10);
  // Not a way to take in free motion: the samples before the touch, where a
  // fits no better than through the mixture, stay free.
  for (Eigen::Index i = 0; i < 10; ++i) EXPECT_EQ(path[static_cast<std::size_t>(i)], 0u) << i;
}

TEST(Decoder, DisallowedTransitionIsNeverTaken) {
  // Evidence says free -> b directly, which the network forbids: the decoder
  // goes through a, which is allowed, as late as it can.
  const std::vector<std::size_t> evidence = {0, 0, 0, 2, 2, 2, 2};
  const auto out = decode_states(scores_favouring(evidence, 5.0), chain(1, 0.1));
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i] != out[i - 1]) {
      const auto& net = chain(1, 0.1);
      EXPECT_TRUE(net.allowed[out[i - 1]][out[i]]) << i;
    }
  EXPECT_EQ(out.front(), 0u);
  EXPECT_EQ(out.back(), 2u);
}

TEST(Decoder, MinimumDurationIsExact) {
  // A run of 3 samples of a with a minimum of 5: the decoder must either
  // make the run 5 long or skip it; with free -> b forbidden it lengthens it
  // (free needs 5 too, so: free 5, a 5, b 7).
  const std::vector<std::size_t> evidence = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2};
  const auto out = decode_states(scores_favouring(evidence, 3.0), chain(5, 0.5));
  std::size_t run = 1;
  for (std::size_t i = 1; i <= out.size(); ++i) {
    if (i == out.size() || out[i] != out[i - 1]) {
      EXPECT_GE(run, 5u) << "run ending at " << i;
      run = 1;
    } else {
      ++run;
    }
  }
  EXPECT_EQ(std::count(out.begin(), out.end(), 1u), 5);
}

TEST(Decoder, StartsInTheInitialState) {
  const std::vector<std::size_t> evidence = {1, 1, 1, 1, 1, 1};
  const auto out = decode_states(scores_favouring(evidence, 2.0), chain(2, 0.1));
  EXPECT_EQ(out.front(), 0u);
  EXPECT_EQ(out.back(), 1u);
}

TEST(Decoder, InputShorterThanTheMinimumIsOneRun) {
  const auto out = decode_states(scores_favouring({0, 0, 0}, 1.0), chain(10, 1.0));
  EXPECT_EQ(out, (std::vector<std::size_t>{0, 0, 0}));
}

TEST(Decoder, NaNScoresAreImpossible) {
  Eigen::MatrixXd s = scores_favouring({0, 1, 1, 1}, 1.0);
  s(2, 1) = std::numeric_limits<double>::quiet_NaN();
  const auto out = decode_states(s, chain(1, 0.1));
  EXPECT_NE(out[2], 1u);
}

TEST(Decoder, MismatchedShapesAreRefused) {
  EXPECT_THROW(decode_states(Eigen::MatrixXd::Zero(4, 2), chain(1, 1.0)), std::invalid_argument);
  DecoderNetwork net = chain(1, 1.0);
  net.may_lift_off = {0, 1};  // one flag short
  EXPECT_THROW(decode_states(Eigen::MatrixXd::Zero(4, 3), net), std::invalid_argument);
  net.may_lift_off = {0, 1, 1};
  net.lift_off_cost = -1.0;
  EXPECT_THROW(decode_states(Eigen::MatrixXd::Zero(4, 3), net), std::invalid_argument);
}

}  // namespace
}  // namespace contactid
