// Phase order, durations, sample times and pose continuity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "contactid/sim/simulate.hpp"
#include "contactid/sim/timeline.hpp"
#include "sim_test_helpers.hpp"

namespace contactid::sim {
namespace {

using Labels = std::vector<std::string>;

TEST(SimTimeline, LabelsFollowThePhasesWithTheirDurations) {
  SimConfig c;
  c.insertions = 3;
  c.rate = 100.0;
  const SimResult r = simulate(c);
  const Labels expected = {"free", "c1",   "c2", "c23", "free", "c1",  "c2",
                           "c23",  "free", "c1", "c2",  "c23",  "free"};
  EXPECT_EQ(test::label_runs(r.trajectory), expected);
  ASSERT_EQ(r.truth.segments.size(), expected.size());

  const double total = 1.0 + 3 * (3.0 + 2.0 + 3.0) + 2 * 1.5 + 1.0;
  ASSERT_EQ(r.trajectory.size(), static_cast<std::size_t>(total * c.rate) + 1);
  ASSERT_EQ(r.trajectory.labels.size(), r.trajectory.size());
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    ASSERT_EQ(r.trajectory.samples[i].t, static_cast<double>(i) / c.rate);
  }

  std::size_t next = 0;
  double t = 0.0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const Segment& s = r.truth.segments[k];
    SCOPED_TRACE("segment " + std::to_string(k));
    EXPECT_EQ(s.state, expected[k]);
    const double duration = s.state == "c1"            ? c.c1_duration
                            : s.state == "c2"          ? c.c2_duration
                            : s.state == "c23"         ? c.c23_duration
                            : k == 0                   ? c.free_start_duration
                            : k + 1 == expected.size() ? c.free_end_duration
                                                       : c.free_between_duration;
    EXPECT_NEAR(s.t_begin, t, 1e-12);
    EXPECT_NEAR(s.t_end - s.t_begin, duration, 1e-12);
    t = s.t_end;
    EXPECT_EQ(s.insertion, s.state == "free" ? -1 : static_cast<int>((k - 1) / 4));
    EXPECT_EQ(s.first_index, next);  // contiguous cover of all samples
    next = s.last_index + 1;
    const std::size_t count = s.last_index - s.first_index + 1;
    EXPECT_NEAR(static_cast<double>(count), duration * c.rate, 1.0);
    for (std::size_t i = s.first_index; i <= s.last_index; ++i) {
      EXPECT_EQ(r.trajectory.labels[i], s.state);
      EXPECT_GE(r.trajectory.samples[i].t, s.t_begin - 1e-12);
      if (k + 1 < expected.size()) {
        EXPECT_LT(r.trajectory.samples[i].t, s.t_end);
      }
    }
  }
  EXPECT_EQ(next, r.trajectory.size());
}

TEST(SimTimeline, SkipsFreePhasesOfZeroDuration) {
  SimConfig c;
  c.insertions = 2;
  c.free_start_duration = 0.0;
  c.free_between_duration = 0.0;
  c.free_end_duration = 0.0;
  const Labels expected = {"c1", "c2", "c23", "c1", "c2", "c23"};
  EXPECT_EQ(test::label_runs(simulate(c).trajectory), expected);
}

// Both sides of every boundary give the same pose, evaluated exactly.
TEST(SimTimeline, PhasesJoinExactly) {
  SimConfig c;
  c.insertions = 3;
  c.spin_rate = 15.0 * kDeg;
  c.spin_in_c1 = true;
  const Timeline timeline(c);
  const auto& phases = timeline.phases();
  ASSERT_EQ(phases.size(), 13u);
  for (std::size_t i = 0; i + 1 < phases.size(); ++i) {
    SCOPED_TRACE("boundary after phase " + std::to_string(i));
    const Pose a = timeline.pose(i, phases[i].duration);
    const Pose b = timeline.pose(i + 1, 0.0);
    EXPECT_LT((a.p - b.p).norm(), 1e-12);
    EXPECT_LT((a.R - b.R).norm(), 1e-12);
    EXPECT_NEAR(phases[i].t_begin + phases[i].duration, phases[i + 1].t_begin, 1e-12);
  }
  // The session starts above and off the first contact, and ends so too.
  const Pose start = timeline.pose(0, 0.0);
  const Pose c1_start = timeline.pose(1, 0.0);
  EXPECT_NEAR(start.p.z() - c1_start.p.z(), c.retreat_height, 1e-15);
  EXPECT_NEAR(test::angle_between(start.R, c1_start.R), c.retreat_tilt, 1e-12);
  const Pose last = timeline.pose(12, phases[12].duration);
  const Pose c23_end = timeline.pose(11, phases[11].duration);
  EXPECT_NEAR(last.p.z() - c23_end.p.z(), c.retreat_height, 1e-15);
}

// The sampled stream has no jumps: each step across a boundary is no larger
// than a few of its neighbours' steps, for positions and for orientations.
TEST(SimTimeline, SampledPosesAreContinuousAcrossBoundaries) {
  SimConfig c;
  c.insertions = 2;
  c.rate = 1000.0;
  c.spin_rate = 10.0 * kDeg;
  const SimResult r = simulate(c);
  const auto& s = r.trajectory.samples;
  std::vector<double> dp(s.size(), 0.0), da(s.size(), 0.0);
  for (std::size_t i = 1; i < s.size(); ++i) {
    const PoseMatrix a = to_matrix(s[i - 1]), b = to_matrix(s[i]);
    dp[i] = (b.p() - a.p()).norm();
    da[i] = test::angle_between(a.R(), b.R());
  }
  std::vector<double> sorted = dp;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double typical = sorted[sorted.size() / 2];
  ASSERT_GT(typical, 1e-6);  // the peg really moves: ~0.01-0.1 m/s at 1 kHz
  for (const Segment& seg : r.truth.segments) {
    const std::size_t b = seg.first_index;
    if (b < 2 || b + 1 >= s.size()) continue;
    SCOPED_TRACE("boundary at sample " + std::to_string(b) + " into " + seg.state);
    EXPECT_LE(dp[b], 3.0 * std::max(dp[b - 1], dp[b + 1]) + 1e-12);
    EXPECT_LE(da[b], 3.0 * std::max(da[b - 1], da[b + 1]) + 1e-12);
    EXPECT_LT(dp[b], 5.0 * typical);
  }
  // And no jumps anywhere else either.
  EXPECT_LT(*std::max_element(dp.begin(), dp.end()), 20.0 * typical);
  EXPECT_LT(*std::max_element(da.begin(), da.end()), 5e-3);  // < 5 rad/s
}

}  // namespace
}  // namespace contactid::sim
