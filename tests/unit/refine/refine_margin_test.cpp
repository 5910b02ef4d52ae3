// The boundary margin: the samples near a change of state that the
// refinement leaves out. A segmentation finds a change where the new state's
// evidence overtakes the old one's, some samples after the physical change
// when the motion leaves the contact from rest; those samples are near the
// contact but not in it, and bias whatever is refined with them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "build_budget.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/segmentation.hpp"
#include "contactid/task/sample_durations.hpp"
#include "peg_support.hpp"
#include "refine_problem.hpp"
#include "refine_support.hpp"

namespace contactid::test {
namespace {

std::vector<PoseMatrix> poses_at_rate(std::size_t n, double period) {
  std::vector<PoseMatrix> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i].t = period * static_cast<double>(i);
  return out;
}

Segment segment(std::size_t first, std::size_t last) {
  Segment s;
  s.state = "c1";
  s.first = first;
  s.last = last;
  return s;
}

TEST(BoundaryMargin, LeavesOutTheMarginOnlyWhereAnotherSegmentMeetsIt) {
  const std::vector<PoseMatrix> input = poses_at_rate(1000, 0.001);
  using Range = std::pair<std::size_t, std::size_t>;
  // Inside the input: 100 ms at 1 kHz off each end.
  EXPECT_EQ(refinement::samples_within_margin(segment(200, 799), input, 0.1), Range(300, 699));
  // At the input's start and end nothing meets it there.
  EXPECT_EQ(refinement::samples_within_margin(segment(0, 499), input, 0.1), Range(0, 399));
  EXPECT_EQ(refinement::samples_within_margin(segment(500, 999), input, 0.1), Range(600, 999));
  // No margin: the whole segment.
  EXPECT_EQ(refinement::samples_within_margin(segment(200, 799), input, 0.0), Range(200, 799));
  // A short segment keeps its middle half: 40 ms of 1 kHz loses 10 ms a side.
  EXPECT_EQ(refinement::samples_within_margin(segment(200, 240), input, 0.1), Range(210, 230));
  EXPECT_EQ(refinement::samples_within_margin(segment(200, 200), input, 0.1), Range(200, 200));
}

TEST(BoundaryMargin, CountsInSecondsWhateverTheRate) {
  const std::vector<PoseMatrix> input = poses_at_rate(100, 0.02);  // 50 Hz
  EXPECT_EQ(refinement::samples_within_margin(segment(20, 79), input, 0.1),
            std::make_pair(std::size_t{25}, std::size_t{74}));
}

// The segments of exact poses as an automatic segmentation may find them:
// each c23 taken to last `late` samples into the retreat that follows it.
// The start is the two-pass estimate of the true segments.
EstimationResult with_late_c23_ends(EstimationResult start, std::size_t late) {
  std::vector<Segment>& segments = start.segments;
  for (std::size_t k = 0; k + 1 < segments.size(); ++k)
    if (segments[k].state == "c23" && segments[k + 1].state == "free") {
      segments[k].last += late;
      segments[k + 1].first += late;
    }
  return start;
}

double worst_error(const RefinementResult& r, const sim::SimResult& sim) {
  double worst = 0.0;
  for (const auto& name : peg_parameters())
    worst = std::max(worst, std::abs(r.parameters.at(name).value - truth(sim, name)));
  return worst;
}

TEST(BoundaryMargin, WhatIsLeftIsExactAndCounted) {
  const sim::SimResult sim = sim::simulate(exact_config(3));
  const EstimationResult start =
      with_late_c23_ends(estimate_labelled({sim.trajectory}, labelled_options()), 4);  // 80 ms
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
  const PoseNoise noise = small_noise();  // exact data: it only weights the rows
  RefinementOptions options = refinement_options();
  options.boundary_margin = 0.0;
  const RefinementResult all = refine(tangent_states(), poses, start, noise, options);
  options.boundary_margin = 0.1;
  const RefinementResult trimmed = refine(tangent_states(), poses, start, noise, options);
  ASSERT_TRUE(all.identifiable) << all.reason;
  ASSERT_TRUE(trimmed.identifiable) << trimmed.reason;
  // The retreat starts from rest: its first 80 ms are within a nanometre of
  // the contact (measured 6.6e-10 m), which is why a segmentation cannot
  // place the change better; without them the rest is exact.
  EXPECT_GT(worst_error(all, sim), 1e-11);
  EXPECT_LT(worst_error(trimmed, sim), 1e-13);
  EXPECT_EQ(all.boundary_samples_left_out, 0u);
  // 5 samples at each inner end of c1, c2 and c23 in each of 3 insertions.
  EXPECT_EQ(trimmed.boundary_samples_left_out, 3u * 3u * 2u * 5u);
  EXPECT_EQ(trimmed.samples + trimmed.boundary_samples_left_out, all.samples);
}

// A sample near a change of state, where the motion is at rest, fits both
// states; which one the segmentation gives it depends on its noise, so the
// samples each state receives there are chosen by their noise, and bias its
// estimate. At 1 kHz there are ~50 such samples at every change, and the
// bias is about one std for three insertions (docs/accuracy.md, "Samples near
// the changes of state"): the automatic segments gave the peg and hole
// radius +0.98 std on average over 20 seeds without the margin, +0.06 with
// it. Here, on two of those logs, the margin brings the answer from the
// automatic segments to that of the true ones.
TEST(BoundaryMargin, AtOneKilohertzTheAutomaticSegmentsGiveTheTrueSegmentsAnswer) {
  if (kSanitizedBuild) GTEST_SKIP() << "a segmentation at 1 kHz takes minutes under the sanitizers";
  TaskConfig task = example_task();
  task.segmentation.window_seconds = 0.6;
  task.segmentation.min_segment_seconds = 0.2;
  task.segmentation.switch_penalty_rate = 50.0;
  task.segmentation = at_sample_period(task.segmentation, 1e-3);
  EstimationOptions estimation = estimation_options(task);
  estimation.window = 0;
  const SegmentationSetup setup = segmentation_setup(task, task_states(task), estimation);
  for (const std::uint64_t seed : {1u, 5u}) {
    sim::SimConfig c;
    c.rate = 1000.0;
    c.insertions = 3;
    c.position_noise = 0.05e-3;
    c.orientation_noise = 0.05 * sim::kDeg;
    c.seed = seed;
    const sim::SimResult sim = sim::simulate(c);
    const std::vector<std::vector<PoseMatrix>> poses{to_matrices(sim.trajectory)};
    const SegmentationOutcome automatic = segment_and_estimate(setup, poses);
    const EstimationResult labelled = estimate_labelled({sim.trajectory}, labelled_options());
    const auto z_radius = [&](const EstimationResult& start, double margin) {
      RefinementOptions options = refinement_options();
      options.boundary_margin = margin;
      const RefinementResult r = refine(tangent_states(), poses, start, automatic.noise, options);
      EXPECT_TRUE(r.identifiable && r.fits) << r.reason;
      const RefinedParameter& p = r.parameters.at("peg_radius");
      return (p.value - truth(sim, "peg_radius")) / p.std;
    };
    const double labelled_z = z_radius(labelled, 0.1);
    const double without = z_radius(automatic.estimate, 0.0);
    const double with = z_radius(automatic.estimate, 0.1);
    std::printf(
        "seed %d: peg radius error / std %+.2f (true segments), %+.2f (automatic), %+.2f "
        "(automatic, 0.1 s margin)\n",
        static_cast<int>(seed), labelled_z, without, with);
    EXPECT_GT(without - labelled_z, 0.7) << seed;
    EXPECT_LT(std::abs(with - labelled_z), 0.35) << seed;
  }
}

}  // namespace
}  // namespace contactid::test
