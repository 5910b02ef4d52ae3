// The simulator's imperfections (compliance, bounces, rim slip; issue 10),
// read back from the sampled poses with the closure of sim_test_helpers.hpp,
// independently of how imperfections.cpp builds them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "contactid/sim/simulate.hpp"
#include "sim_test_helpers.hpp"

namespace contactid::sim {
namespace {

constexpr double kTol = 1e-12;

SimConfig three_insertions() {
  SimConfig c;
  c.insertions = 3;
  return c;
}

// Depth by which the near rim point is inside the peg's side: r minus its
// distance from the peg axis.
double rim_depth(const test::SampleGeometry& g, const Eigen::Vector3d& rim, double r) {
  const Eigen::Vector3d centre_of_tip = g.lowest - r * (g.R * g.m_low);
  const Eigen::Vector3d rel = rim - centre_of_tip;
  return r - (rel - rel.dot(g.axis) * g.axis).norm();
}

bool inside_a_bounce(const SimResult& r, double t) {
  return std::any_of(r.truth.bounces.begin(), r.truth.bounces.end(),
                     [&](const BounceTruth& b) { return t > b.t_begin && t < b.t_end; });
}

TEST(SimImperfections, ComplianceStaysWithinItsDepthAtEveryContact) {
  SimConfig c = three_insertions();
  c.compliance = 5e-6;
  const SimResult r = simulate(c);
  const auto insertion = test::insertion_per_sample(r);
  const Eigen::Vector2d centre(c.hole_center_x, c.hole_center_y);
  double deepest_c1 = 0.0, deepest_c2 = 0.0;
  for (std::size_t i = 0; i < r.exact.size(); ++i) {
    const std::string& label = r.exact.labels[i];
    if (label == "free") continue;
    SCOPED_TRACE("sample " + std::to_string(i) + " " + label);
    const auto g = test::geometry_of(r.exact.samples[i], c);
    const InsertionGeometry& ins = r.truth.insertions.at(insertion[i]);
    if (label == "c1") {
      const double depth = c.surface_height - g.lowest.z();
      EXPECT_GE(depth, -kTol);
      EXPECT_LE(depth, c.compliance + kTol);
      deepest_c1 = std::max(deepest_c1, depth);
      continue;
    }
    const double near = rim_depth(g, ins.near_rim, c.peg_radius);
    EXPECT_GE(near, -kTol);
    EXPECT_LE(near, c.compliance + kTol);
    if (label == "c2") deepest_c2 = std::max(deepest_c2, near);
    if (label == "c23") {
      const double far = (g.leading.head<2>() - centre).norm() - c.hole_radius;
      EXPECT_GE(far, -1e-9);
      EXPECT_LE(far, c.compliance);
    }
  }
  // The penetration reaches most of its depth somewhere (three sinusoids
  // about half the depth each way).
  EXPECT_GT(deepest_c1, 0.6 * c.compliance);
  EXPECT_GT(deepest_c2, 0.6 * c.compliance);
}

TEST(SimImperfections, PosesStayContinuousAcrossEveryPhaseBoundary) {
  SimConfig c = three_insertions();
  c.compliance = 5e-6;
  c.bounce_rate = 2.0;
  c.rim_slip = 3e-4;
  const Timeline timeline(c);
  const auto& phases = timeline.phases();
  for (std::size_t k = 0; k + 1 < phases.size(); ++k) {
    const Pose end = timeline.pose(k, phases[k].duration);
    const Pose start = timeline.pose(k + 1, 0.0);
    EXPECT_LT((end.p - start.p).norm(), kTol) << k;
    EXPECT_LT(test::angle_between(end.R, start.R), kTol) << k;
  }
}

TEST(SimImperfections, BouncesLiftOffAndTheirSamplesAreLabelledFree) {
  SimConfig c = three_insertions();
  c.bounce_rate = 2.0;
  c.rate = 500.0;
  const SimResult r = simulate(c);
  ASSERT_FALSE(r.truth.bounces.empty());
  const auto insertion = test::insertion_per_sample(r);
  std::size_t lifted = 0;
  for (std::size_t i = 0; i < r.exact.size(); ++i) {
    const double t = r.exact.samples[i].t;
    const bool bouncing = inside_a_bounce(r, t);
    if (bouncing) {
      EXPECT_EQ(r.exact.labels[i], "free") << i;
      ++lifted;
    }
    if (insertion[i] < 0) continue;
    // The phase the sample belongs to, from the truth segments.
    const auto seg = std::find_if(r.truth.segments.begin(), r.truth.segments.end(),
                                  [&](auto& s) { return i >= s.first_index && i <= s.last_index; });
    if (seg->state != "c1") continue;
    const auto g = test::geometry_of(r.exact.samples[i], c);
    const double lift = g.lowest.z() - c.surface_height;
    if (bouncing) {
      EXPECT_GT(lift, 0.0) << i;
      EXPECT_LE(lift, c.bounce_height + kTol) << i;
    } else {
      EXPECT_NEAR(lift, 0.0, kTol) << i;
    }
  }
  EXPECT_GT(lifted, 0u);
  for (const BounceTruth& b : r.truth.bounces) {
    EXPECT_TRUE(b.state == "c1" || b.state == "c2") << b.state;
    EXPECT_NEAR(b.t_end - b.t_begin, c.bounce_duration, 1e-12);
    // Away from the phase's ends, so the phases stay the segments.
    const auto& seg = *std::find_if(r.truth.segments.begin(), r.truth.segments.end(), [&](auto& s) {
      return b.t_begin >= s.t_begin && b.t_end <= s.t_end;
    });
    EXPECT_EQ(seg.state, b.state);
    EXPECT_GE(b.t_begin - seg.t_begin, 0.1 - 1e-9);
    EXPECT_GE(seg.t_end - b.t_end, 0.1 - 1e-9);
  }
}

TEST(SimImperfections, BouncesComeAtTheirRate) {
  SimConfig c = three_insertions();
  c.bounce_rate = 1.0;
  std::size_t bounces = 0;
  const int seeds = 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    c.seed = static_cast<std::uint64_t>(seed);
    bounces += simulate(c).truth.bounces.size();
  }
  // Poisson at 1/s over 5 s of c1 and c2 per insertion: 300 expected, fewer
  // kept where two draws fall within two bounce lengths (a few percent).
  const double expected = c.bounce_rate * (c.c1_duration + c.c2_duration) * c.insertions * seeds;
  EXPECT_GT(static_cast<double>(bounces), 0.85 * expected);
  EXPECT_LT(static_cast<double>(bounces), expected + 3.0 * std::sqrt(expected));
}

TEST(SimImperfections, TheRimContactSlidesOutAndBackDuringC2) {
  SimConfig c = three_insertions();
  c.rim_slip = 3e-4;
  const SimResult r = simulate(c);
  const Eigen::Vector3d centre(c.hole_center_x, c.hole_center_y, c.surface_height);
  std::vector<double> largest(static_cast<std::size_t>(c.insertions), 0.0);
  for (const auto& seg : r.truth.segments) {
    if (seg.state != "c2") continue;
    const InsertionGeometry& ins = r.truth.insertions.at(seg.insertion);
    for (std::size_t i = seg.first_index; i <= seg.last_index; ++i) {
      const auto g = test::geometry_of(r.exact.samples[i], c);
      // Where the underside generator crosses the surface plane: on the rim.
      const Eigen::Vector3d x = g.lowest + (c.surface_height - g.lowest.z()) / g.axis.z() * g.axis;
      EXPECT_NEAR((x - centre).norm(), c.hole_radius, 1e-12) << i;
      const double slide = (x - ins.near_rim).norm();
      EXPECT_LE(slide, 1.01 * c.rim_slip) << i;
      if (i == seg.first_index) {
        EXPECT_LT(slide, 1e-12);
      }
      largest[static_cast<std::size_t>(seg.insertion)] =
          std::max(largest[static_cast<std::size_t>(seg.insertion)], slide);
    }
  }
  // The peak slide is drawn in [0.5, 1] rim_slip (as a chord of the rim).
  for (double s : largest) {
    EXPECT_GE(s, 0.49 * c.rim_slip);
    EXPECT_LE(s, 1.01 * c.rim_slip);
  }
  // c23 starts at the rim point c1 ended on.
  for (const auto& seg : r.truth.segments) {
    if (seg.state != "c23") continue;
    const auto g = test::geometry_of(r.exact.samples[seg.first_index], c);
    EXPECT_NEAR(rim_depth(g, r.truth.insertions.at(seg.insertion).near_rim, c.peg_radius), 0.0,
                1e-9);
  }
}

TEST(SimImperfections, TheyLeaveTheSensorNoiseAsItWas) {
  SimConfig plain = three_insertions();
  plain.position_noise = 5e-5;
  plain.orientation_noise = 0.05 * kDeg;
  SimConfig imperfect = plain;
  imperfect.compliance = 5e-6;
  imperfect.bounce_rate = 1.0;
  imperfect.rim_slip = 2e-4;
  const SimResult a = simulate(plain), b = simulate(imperfect);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  double differs = 0.0;
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const PoseMatrix na = to_matrix(a.trajectory.samples[i]), ea = to_matrix(a.exact.samples[i]);
    const PoseMatrix nb = to_matrix(b.trajectory.samples[i]), eb = to_matrix(b.exact.samples[i]);
    EXPECT_LT(((na.p() - ea.p()) - (nb.p() - eb.p())).norm(), 1e-15) << i;
    differs = std::max(differs, (ea.p() - eb.p()).norm());
  }
  EXPECT_GT(differs, 1e-6);  // the motions themselves do differ
}

TEST(SimImperfections, OutOfRangeSettingsAreRefused) {
  SimConfig c;
  c.compliance = -1e-6;
  c.bounce_rate = -1.0;
  c.bounce_duration = 0.0;
  c.bounce_height = -1e-3;
  c.rim_slip = 1.0;
  const auto errors = config_errors(c);
  auto has = [&](const std::string& start) {
    return std::any_of(errors.begin(), errors.end(),
                       [&](const std::string& e) { return e.rfind(start, 0) == 0; });
  };
  EXPECT_TRUE(has("compliance: -1e-06 must be >= 0"));
  EXPECT_TRUE(has("bounce_rate: -1 must be >= 0"));
  EXPECT_TRUE(has("bounce_duration: 0 must be > 0"));
  EXPECT_TRUE(has("bounce_height: -0.001 must be >= 0"));
  EXPECT_TRUE(has("rim_slip: 1 m exceeds"));
  // The largest accepted slip is accepted.
  SimConfig ok;
  ok.rim_slip = max_rim_slip(ok);
  EXPECT_TRUE(config_errors(ok).empty());
}

}  // namespace
}  // namespace contactid::sim
