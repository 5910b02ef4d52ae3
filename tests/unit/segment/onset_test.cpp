// The onset of a contact (segment/onset_placement.hpp): the hinge fit on
// exact and on noisy synthetic failures, against the Cramér-Rao bound of
// the same model, and the placement of free -> contact changes on simulated
// insertions whose touch-down bounces.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "build_budget.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/agreement.hpp"
#include "contactid/segment/onset_placement.hpp"
#include "contactid/segment/segmentation.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

constexpr double kPeriod = 0.02;  // 50 Hz

// Samples 0..n-1, the contact's failure c0 + c2 tau^2 + c3 tau^3 on the
// free side of t0, c0 on the other, one column per (c2, c3) pair.
struct Hinge {
  double t0 = 0.0;
  OnsetSide side = OnsetSide::reaching;
  Eigen::VectorXd c0, c2, c3;

  double tau(double t) const { return std::max(0.0, side == OnsetSide::leaving ? t - t0 : t0 - t); }
  Eigen::MatrixXd at(const std::vector<double>& t) const {
    Eigen::MatrixXd e(static_cast<Eigen::Index>(t.size()), c0.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double u = tau(t[i]);
      e.row(static_cast<Eigen::Index>(i)) = (c0 + c2 * u * u + c3 * u * u * u).transpose();
    }
    return e;
  }
};

std::vector<double> times(std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = 3.0 + kPeriod * static_cast<double>(i);
  return t;
}

// Onsets a quarter sample apart over samples [first, last], as place_onsets makes them.
std::vector<double> quarter_candidates(const std::vector<double>& t, std::size_t first,
                                       std::size_t last) {
  std::vector<double> c;
  for (std::size_t j = first; j <= last; ++j)
    for (int q = 0; q < 4; ++q) c.push_back(t[j] - q * (t[j] - t[j - 1]) / 4.0);
  return c;
}

TEST(OnsetFit, AnExactHingeIsFoundAtItsOnsetOnEitherSide) {
  const std::vector<double> t = times(60);
  const std::vector<double> candidates = quarter_candidates(t, 15, 45);
  for (const OnsetSide side : {OnsetSide::reaching, OnsetSide::leaving}) {
    Hinge h;
    h.side = side;
    h.t0 = t[30] - 0.25 * kPeriod;  // a candidate
    h.c0 = Eigen::Vector2d(0.3, -1.1);
    h.c2 = Eigen::Vector2d(40.0, 0.0);  // (per s^2, s^3: whitened units)
    h.c3 = Eigen::Vector2d(900.0, -2500.0);
    const OnsetFit fit = fit_onset(t, h.at(t), candidates, side);
    ASSERT_TRUE(fit.found);
    EXPECT_EQ(fit.onset, h.t0);
    EXPECT_LT(fit.sum_of_squares, 1e-20);
    ASSERT_EQ(fit.sums_of_squares.size(), candidates.size());
    // A quarter sample off costs a clear misfit.
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (candidates[c] != h.t0) {
        EXPECT_GT(fit.sums_of_squares[c], 1e-6) << candidates[c];
      }
    }
  }
}

TEST(OnsetFit, TheGrowthCannotDipBeforeItRises) {
  // c2 and c3 of opposite signs: the failure first dips below c0, then
  // rises. No monotone hinge fits that exactly; one with signs alike does.
  const std::vector<double> t = times(60);
  const std::vector<double> candidates = quarter_candidates(t, 15, 45);
  Hinge h;
  h.t0 = t[30];
  h.c0 = Eigen::VectorXd::Constant(1, 0.2);
  h.c2 = Eigen::VectorXd::Constant(1, -200.0);
  h.c3 = Eigen::VectorXd::Constant(1, 3000.0);
  const OnsetFit dipping = fit_onset(t, h.at(t), candidates, OnsetSide::reaching);
  h.c2(0) = 200.0;
  const OnsetFit rising = fit_onset(t, h.at(t), candidates, OnsetSide::reaching);
  const std::size_t at_t0 = static_cast<std::size_t>(
      std::find(candidates.begin(), candidates.end(), h.t0) - candidates.begin());
  EXPECT_GT(dipping.sums_of_squares[at_t0], 1e-3);
  EXPECT_LT(rising.sums_of_squares[at_t0], 1e-20);
}

// Cramér-Rao bound of t0 for one column with unit noise: the Fisher matrix
// of (t0, c0, c2, c3) summed over the samples.
double onset_bound(const Hinge& h, const std::vector<double>& t) {
  Eigen::Matrix4d fisher = Eigen::Matrix4d::Zero();
  for (const double ti : t) {
    const double u = h.tau(ti);
    const double growth = 2.0 * h.c2(0) * u + 3.0 * h.c3(0) * u * u;  // d/dtau
    Eigen::Vector4d g;
    g << (h.side == OnsetSide::reaching ? growth : -growth), 1.0, u * u, u * u * u;
    fisher += g * g.transpose();
  }
  return std::sqrt(fisher.inverse()(0, 0));
}

TEST(OnsetFit, NoisyOnsetsScatterAsTheirBoundSays) {
  // A touch-down like the simulator's at 0.05 mm: the failure reaches ~30
  // noise stds 0.2 s before the contact.
  const std::vector<double> t = times(61);
  const std::vector<double> candidates = quarter_candidates(t, 20, 50);
  Hinge h;
  h.t0 = t[30] - 0.5 * kPeriod;
  h.c0 = Eigen::VectorXd::Constant(1, 0.0);
  h.c2 = Eigen::VectorXd::Constant(1, 300.0);
  h.c3 = Eigen::VectorXd::Constant(1, 2000.0);
  const double bound = onset_bound(h, t);
  const Eigen::MatrixXd clean = h.at(t);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> unit;
  const int trials = test::for_this_build(400, 100);
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < trials; ++k) {
    Eigen::MatrixXd e = clean;
    for (Eigen::Index i = 0; i < e.rows(); ++i) e(i, 0) += unit(rng);
    const OnsetFit fit = fit_onset(t, e, candidates, OnsetSide::reaching);
    ASSERT_TRUE(fit.found);
    sum += fit.onset - h.t0;
    sum2 += (fit.onset - h.t0) * (fit.onset - h.t0);
  }
  const double mean = sum / trials, rms = std::sqrt(sum2 / trials);
  std::printf("onset error: mean %+.2f ms, RMS %.2f ms, bound %.2f ms (a sample is 20 ms)\n",
              1e3 * mean, 1e3 * rms, 1e3 * bound);
  // The candidates' quarter-sample grid adds at most ~kPeriod / 8 in quadrature.
  EXPECT_LT(rms, 1.3 * std::hypot(bound, kPeriod / 8.0));
  EXPECT_GT(rms, 0.7 * bound);
  EXPECT_LT(std::abs(mean), 4.0 * rms / std::sqrt(trials) + kPeriod / 8.0);
}

TEST(OnsetFit, TooFewSamplesOrNoCandidatesFindNothingAndShapesMustAgree) {
  const std::vector<double> t = times(10);
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(10, 1);
  EXPECT_FALSE(fit_onset(t, e, std::vector<double>{}, OnsetSide::reaching).found);
  for (Eigen::Index i = 0; i < 6; ++i) e(i, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fit_onset(t, e, std::vector<double>{t[5]}, OnsetSide::reaching).found);
  e(5, 0) = 0.0;  // five usable rows: enough for three terms and two to spare
  EXPECT_TRUE(fit_onset(t, e, std::vector<double>{t[5]}, OnsetSide::reaching).found);
  EXPECT_THROW(
      fit_onset(std::vector<double>(9, 0.0), e, std::vector<double>{t[5]}, OnsetSide::reaching),
      std::invalid_argument);
}

sim::SimConfig bouncing(std::uint64_t seed) {
  sim::SimConfig c;
  c.position_noise = 2e-5;
  c.orientation_noise = 0.02 * sim::kDeg;
  c.compliance = 5e-6;
  c.bounce_rate = 0.5;
  c.rim_slip = 2e-4;
  c.insertions = 3;
  c.seed = seed;
  return c;
}

SegmentationOutcome segmented(const sim::SimResult& sim, double reach_seconds) {
  const TaskConfig& task = test::example_task();
  EstimationOptions estimation = estimation_options(task);
  estimation.window = 0;
  SegmentationSetup setup = segmentation_setup(task, test::task_states(task), estimation);
  setup.onsets.reach_seconds = reach_seconds;
  return segment_and_estimate(setup, {to_matrices(sim.trajectory)});
}

std::vector<std::string> phases(const sim::SimResult& sim) {
  std::vector<std::string> phase(sim.trajectory.size());
  for (const auto& s : sim.truth.segments)
    std::fill(phase.begin() + static_cast<long>(s.first_index),
              phase.begin() + static_cast<long>(s.last_index) + 1, s.state);
  return phase;
}

TEST(PlaceOnsets, TouchDownsAreFoundWithinTwoSamplesAndNoOtherChangeMoves) {
  // 0.02 mm, bounces: seeds 1-30 of scripts/automatic_accuracy.py gave
  // free -> c1 at -2 .. +9 samples without the onsets, -2 .. +2 with them.
  int worst_without = 0, worst_with = 0;
  for (std::uint64_t seed = 1; seed <= test::for_this_build<std::uint64_t>(12, 3); ++seed) {
    const sim::SimResult sim = sim::simulate(bouncing(seed));
    const SegmentationOutcome without = segmented(sim, 0.0), with = segmented(sim, 0.4);
    EXPECT_EQ(without.onsets_moved, 0u);
    const Agreement before = compare_segmentations(without.states, {phases(sim)});
    const Agreement after = compare_segmentations(with.states, {phases(sim)});
    ASSERT_EQ(before.boundaries.size(), after.boundaries.size()) << seed;
    std::size_t moved = 0;
    for (std::size_t b = 0; b < after.boundaries.size(); ++b) {
      const BoundaryOffset &x = before.boundaries[b], &y = after.boundaries[b];
      ASSERT_TRUE(x.offset && y.offset) << seed;
      if (y.from == "free" && y.to == "c1") {
        worst_without = std::max(worst_without, static_cast<int>(std::abs(*x.offset)));
        worst_with = std::max(worst_with, static_cast<int>(std::abs(*y.offset)));
        EXPECT_LE(std::abs(*y.offset), 2) << seed << " at sample " << y.sample;
        moved += *x.offset != *y.offset;
      } else {
        EXPECT_EQ(*x.offset, *y.offset) << seed << " " << y.from << " -> " << y.to;
      }
    }
    EXPECT_EQ(with.onsets_moved, moved) << seed;
  }
  std::printf("free -> c1, worst offset: %d samples without the onsets, %d with\n", worst_without,
              worst_with);
}

TEST(PlaceOnsets, AChangeStaysWhereTheApproachIsNotSeen) {
  // A decoded touch-down 5 samples late; the onset moves it back, unless the
  // approach before it is screened out (excluded poses) or the contact
  // cannot be judged (a parameter not estimated).
  sim::SimConfig one = bouncing(2);
  one.insertions = 1;  // one touch-down
  const sim::SimResult sim = sim::simulate(one);
  std::vector<PoseMatrix> poses = to_matrices(sim.trajectory);
  const std::vector<std::string> truth = phases(sim);
  std::size_t touch = 1;
  while (!(truth[touch - 1] == "free" && truth[touch] == "c1")) ++touch;
  std::vector<std::string> late = truth;
  for (std::size_t k = touch; k < touch + 5; ++k) late[k] = "free";

  const TaskConfig& task = test::example_task();
  const std::vector<StateModel> states = test::task_states(task);
  EstimationOptions estimation = estimation_options(task);
  const SegmentationSetup setup = segmentation_setup(task, states, estimation);
  EstimationResult estimate;
  for (const auto& [name, value] : sim.truth.parameters)
    estimate.parameters[name] = {value, 1e-5, "truth", 1};
  const PoseNoise noise{2e-5, 0.02 * sim::kDeg, 0};
  const OnsetSettings on{0.4};
  std::size_t moved = 0;
  const auto placed =
      place_onsets(late, poses, states, setup.network, estimate, noise, setup.scores, on, &moved);
  EXPECT_EQ(moved, 1u);
  std::size_t found = 1;
  while (!(placed[found - 1] == "free" && placed[found] == "c1")) ++found;
  EXPECT_LE(std::abs(static_cast<long>(found) - static_cast<long>(touch)), 2);

  EstimationResult partial = estimate;
  partial.parameters.erase("surface_height");
  EXPECT_EQ(
      place_onsets(late, poses, states, setup.network, partial, noise, setup.scores, on, &moved),
      late);
  EXPECT_EQ(moved, 0u);
  for (std::size_t k = touch - 20; k < touch + 5; ++k) poses[k].excluded = true;
  EXPECT_EQ(
      place_onsets(late, poses, states, setup.network, estimate, noise, setup.scores, on, &moved),
      late);
  EXPECT_EQ(moved, 0u);
  EXPECT_EQ(place_onsets(late, poses, states, setup.network, estimate, noise, setup.scores,
                         OnsetSettings{0.0}, &moved),
            late);
  EXPECT_THROW(place_onsets(std::vector<std::string>(3, "free"), poses, states, setup.network,
                            estimate, noise, setup.scores, on),
               std::invalid_argument);
}

}  // namespace
}  // namespace contactid
