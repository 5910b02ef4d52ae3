// Contact c4 (the tip rim on the hole rim, plugins/peg_in_hole/c4_exact.cpp)
// in the automatic segmentation: a state with no rows, scored by its exact
// condition at the loop's estimates (segment/exact_scores.hpp), on the
// simulator's c4 probes (SimConfig::c4_duration), then refined with the rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "build_budget.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/refine/refinement.hpp"
#include "contactid/segment/agreement.hpp"
#include "contactid/segment/exact_scores.hpp"
#include "contactid/segment/segmentation.hpp"
#include "noisy_insertion.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

sim::SimConfig probing(std::uint64_t seed) {
  sim::SimConfig c = test::noisy_insertion(seed, 3);
  c.c4_duration = 2.0;
  return c;
}

std::size_t index_of(const std::vector<StateModel>& states, const std::string& name) {
  for (std::size_t s = 0; s < states.size(); ++s)
    if (states[s].name == name) return s;
  return states.size();
}

TEST(C4Segmentation, OnlyAStateWithoutUnknownsIsScoredByItsExactConditions) {
  // Every contact of the peg has an exact condition; only c4 has no
  // unknowns for rows to determine.
  const TaskConfig task = test::task_with_c4();
  const std::vector<StateModel> states = test::task_states(task);
  for (const StateModel& s : states) EXPECT_EQ(s.only_exact_conditions(), s.name == "c4") << s.name;
  EXPECT_EQ(states[index_of(states, "c4")].exact_parameters(),
            (std::vector<std::string>{"peg_radius", "peg_length", "surface_height", "hole_center_x",
                                      "hole_center_y", "hole_radius"}));
}

TEST(C4Segmentation, ItsScoreIsTheWhitenedConditionWhereItHoldsAndTheCapElsewhere) {
  const TaskConfig task = test::task_with_c4();
  const std::vector<StateModel> states = test::task_states(task);
  const StateModel& c4 = states[index_of(states, "c4")];
  sim::SimConfig c = probing(1);
  c.position_noise = 0.0;
  c.orientation_noise = 0.0;
  const auto sim = sim::simulate(c);
  const std::vector<PoseMatrix> poses = to_matrices(sim.exact);
  FixedValues truth;
  for (const auto& [name, value] : sim.truth.parameters) {
    truth.values[name] = value;
    truth.covariance[name][name] = 1e-12;  // 1 um
  }
  const PoseNoise noise{5e-5, 0.05 * sim::kDeg, 0};
  ScoreSettings settings;
  const double log_kappa = std::log(settings.outlier_scale);
  const double shrink = 1.0 - 1.0 / (settings.outlier_scale * settings.outlier_scale);
  const double capped = log_kappa - 0.5 * shrink * settings.residual_cap;
  const StateScores exact = exact_condition_scores(c4, poses, truth, noise, settings);
  // The condition holds to rounding on the probes; the noise's mean shift is
  // second order, a twentieth of its std here.
  std::size_t probes = 0, elsewhere = 0, against = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (sim.trajectory.labels[i] == "c4") {
      EXPECT_NEAR(exact.score[i], log_kappa, 5e-3) << i;  // |e| < 0.1
      EXPECT_TRUE(exact.windows.accepted[i]) << i;
      ++probes;
    } else if (sim.trajectory.labels[i] == "free" || sim.trajectory.labels[i] == "c1") {
      elsewhere += exact.score[i] < 0.0;
      ++against;
    }
  }
  EXPECT_EQ(probes, 300u);
  // Off the probes the contact does not hold (in c1 the tip rim does not
  // cross the surface plane inside the hole's reach), except within a few
  // samples of them and of c1's end at the rim.
  std::printf("free and c1 samples the contact does not fit: %zu of %zu\n", elsewhere, against);
  EXPECT_GT(elsewhere, against * 97 / 100);
  // A hole radius 0.5 mm off: the probes' evidence falls by more than two
  // changes of state cost. Not at every sample: the tip's height noise
  // (0.05 mm, and 0.09 mm from 0.05 deg over the 0.1 m peg) moves the
  // crossings along the nearly level tip rim several times as far, so the
  // condition's std is a few tenths of a millimetre.
  FixedValues off = truth;
  off.values["hole_radius"] += 5e-4;
  const StateScores wrong = exact_condition_scores(c4, poses, off, noise, settings);
  double at_truth = 0.0, at_wrong = 0.0;
  double smallest_std = 1.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (sim.trajectory.labels[i] != "c4") continue;
    at_truth += exact.score[i];
    at_wrong += wrong.score[i];
    smallest_std = std::min(smallest_std, 5e-4 / wrong.windows.residual_std[i]);
  }
  std::printf(
      "probes' evidence: %.1f at the truth, %.1f with R_h 0.5 mm off; the condition's "
      "std at least %.3f mm\n",
      at_truth, at_wrong, smallest_std * 1e3);
  EXPECT_LT(at_wrong, at_truth - 2.0 * task.segmentation.switch_penalty);
  // Not yet known (the loop's first round): nothing can be said.
  FixedValues unknown = truth;
  unknown.values.erase("hole_radius");
  for (double s : exact_condition_scores(c4, poses, unknown, noise, settings).score)
    ASSERT_EQ(s, capped);
}

TEST(C4Segmentation, TheProbesAreFoundAndRefinedWithTheRest) {
  const TaskConfig task = test::task_with_c4();
  EstimationOptions estimation = estimation_options(task);
  estimation.window = 0;
  const std::vector<StateModel> states = test::task_states(task);
  const SegmentationSetup setup = segmentation_setup(task, states, estimation);
  for (std::uint64_t seed = 1; seed <= test::for_this_build<std::uint64_t>(3, 1); ++seed) {
    const auto sim = sim::simulate(probing(seed));
    const std::vector<std::vector<PoseMatrix>> poses = {to_matrices(sim.trajectory)};
    const SegmentationOutcome outcome = segment_and_estimate(setup, poses);
    const Agreement agreement = compare_segmentations(outcome.states, {sim.trajectory.labels});
    EXPECT_EQ(agreement.fraction_over({"c4"}), 1.0) << seed;
    EXPECT_GE(agreement.fraction_over({"c1", "c2", "c23"}), 0.97) << seed;
    // The probes' ends are found within 5 samples: the peg leaves the rim
    // from rest, within noise of it for a few samples (as c23 -> free).
    for (const auto& b : agreement.boundaries) {
      ASSERT_TRUE(b.offset.has_value()) << seed << " " << b.from << " -> " << b.to;
      if (b.from == "c4" || b.to == "c4") {
        EXPECT_LE(std::abs(*b.offset), 5) << seed;
      }
    }
    // Nothing for the two passes, and they say why.
    EXPECT_NE(std::find(outcome.estimate.notes.begin(), outcome.estimate.notes.end(),
                        "state c4: no rows, only exact conditions: no two-pass estimate (the "
                        "refinement uses them)"),
              outcome.estimate.notes.end())
        << seed;
    const RefinementResult refined =
        refine(states, poses, outcome.estimate, outcome.noise, refinement_options(task));
    ASSERT_TRUE(refined.identifiable) << refined.reason;
    EXPECT_NE(std::find(refined.exact_states.begin(), refined.exact_states.end(), "c4"),
              refined.exact_states.end());
    for (const auto& [name, truth] : sim.truth.parameters) {
      const auto& p = refined.parameters.at(name);
      EXPECT_LT(std::abs(p.value - truth), 3.0 * p.std) << seed << " " << name;
    }
    // Without c4 in the task the probes are free motion: the peg and hole
    // radii are less well known.
    const TaskConfig& plain = test::example_task();
    const std::vector<StateModel> plain_states = test::task_states(plain);
    EstimationOptions plain_estimation = estimation_options(plain);
    plain_estimation.window = 0;
    const SegmentationOutcome without =
        segment_and_estimate(segmentation_setup(plain, plain_states, plain_estimation), poses);
    const RefinementResult less =
        refine(plain_states, poses, without.estimate, without.noise, refinement_options(plain));
    ASSERT_TRUE(less.identifiable) << less.reason;
    EXPECT_LT(refined.parameters.at("peg_radius").std, 0.8 * less.parameters.at("peg_radius").std)
        << seed;
  }
}

}  // namespace
}  // namespace contactid
