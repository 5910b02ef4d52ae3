// The c4 probe (SimConfig::c4_duration): the phase order, and the contact
// itself checked by an oracle of its own on the exact poses: the tip rim's
// crossings of the surface plane found by bisection, the peg's rim and side
// sampled for any point below the surface outside the hole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "contactid/sim/simulate.hpp"
#include "sim_test_helpers.hpp"

namespace contactid::sim {
namespace {

SimConfig probing(int insertions) {
  SimConfig c;
  c.insertions = insertions;
  c.c4_duration = 2.0;
  c.rate = 200.0;
  return c;
}

struct Crossings {
  std::vector<double> distances;  ///< from the hole axis, horizontally
};

Crossings tip_rim_crossings(const SimConfig& c, const Eigen::Matrix3d& R,
                            const Eigen::Vector3d& p) {
  const auto point = [&](double a) {
    return Eigen::Vector3d(p + R * Eigen::Vector3d(c.peg_radius * std::cos(a),
                                                   c.peg_radius * std::sin(a), c.peg_length));
  };
  const auto height = [&](double a) { return point(a).z() - c.surface_height; };
  Crossings out;
  constexpr int kSteps = 2048;
  for (int i = 0; i < kSteps; ++i) {
    double lo = 2.0 * M_PI * i / kSteps, hi = 2.0 * M_PI * (i + 1) / kSteps;
    if ((height(lo) < 0) == (height(hi) < 0)) continue;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      ((height(mid) < 0) == (height(lo) < 0) ? lo : hi) = mid;
    }
    const Eigen::Vector3d x = point(0.5 * (lo + hi));
    out.distances.push_back(std::hypot(x.x() - c.hole_center_x, x.y() - c.hole_center_y));
  }
  std::sort(out.distances.begin(), out.distances.end());
  return out;
}

// The largest horizontal distance from the hole axis of a point of the peg's
// rim or side (up to 5 mm from the tip) that is below the surface.
double deepest_reach(const SimConfig& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  double reach = 0.0;
  for (int i = 0; i < 1440; ++i) {
    const double a = 2.0 * M_PI * i / 1440;
    for (int k = 0; k <= 50; ++k) {
      const double w = -5e-3 * k / 50;
      const Eigen::Vector3d x =
          p + R * Eigen::Vector3d(c.peg_radius * std::cos(a), c.peg_radius * std::sin(a),
                                  c.peg_length + w);
      if (x.z() < c.surface_height)
        reach = std::max(reach, std::hypot(x.x() - c.hole_center_x, x.y() - c.hole_center_y));
    }
  }
  return reach;
}

TEST(SimC4Probe, EachInsertionBeginsWithAProbeAndFreeMotionOnToC1) {
  const SimResult r = simulate(probing(2));
  const std::vector<std::string> expected = {"free", "c4",   "free", "c1", "c2",  "c23", "free",
                                             "c4",   "free", "c1",   "c2", "c23", "free"};
  EXPECT_EQ(test::label_runs(r.trajectory), expected);
  for (const auto& seg : r.truth.segments) {
    if (seg.state == "c4") {
      EXPECT_NEAR(seg.t_end - seg.t_begin, 2.0, 1e-12);
    }
  }
}

TEST(SimC4Probe, OneTipRimPointIsOnTheHoleRimAndNothingElseIsBelowTheSurfaceOutsideTheHole) {
  SimConfig c = probing(3);
  c.hole_center_x = 0.21;
  c.hole_center_y = -0.07;
  const SimResult r = simulate(c);
  std::size_t checked = 0;
  for (const auto& seg : r.truth.segments) {
    if (seg.state != "c4") continue;
    for (std::size_t i = seg.first_index; i <= seg.last_index; i += 5) {
      const test::SampleGeometry g = test::geometry_of(r.exact.samples[i], c);
      const Crossings x = tip_rim_crossings(c, g.R, g.p);
      ASSERT_EQ(x.distances.size(), 2u) << i;
      EXPECT_NEAR(x.distances[1], c.hole_radius, 1e-12) << i;
      // The other inside by a margin: one contact, not two.
      EXPECT_LT(x.distances[0], c.hole_radius - 2e-4) << i;
      EXPECT_LT(g.lowest.z(), c.surface_height - 0.9e-4) << i;
      const double reach = deepest_reach(c, g.R, g.p);
      EXPECT_LE(reach, c.hole_radius + 1e-12) << i;
      EXPECT_GT(reach, c.hole_radius - 5e-5) << i;  // the sampling reaches the contact
      ++checked;
    }
  }
  EXPECT_GT(checked, 200u);
}

TEST(SimC4Probe, ItIsOffByDefaultAndLeavesTheInsertionAsItWas) {
  SimConfig c;
  c.insertions = 2;
  const SimResult plain = simulate(c);
  const auto runs = test::label_runs(plain.trajectory);
  EXPECT_EQ(std::count(runs.begin(), runs.end(), "c4"), 0);
  c.c4_duration = 1.0;
  const SimResult probed = simulate(c);
  // The insertions' own phases are the same motion, shifted in time.
  const auto c1_of = [](const SimResult& r) {
    for (const auto& s : r.truth.segments)
      if (s.state == "c1") return s;
    return Segment{};
  };
  const Segment a = c1_of(plain), b = c1_of(probed);
  ASSERT_EQ(a.last_index - a.first_index, b.last_index - b.first_index);
  for (std::size_t k = 0; k <= a.last_index - a.first_index; ++k) {
    const auto& pa = plain.exact.samples[a.first_index + k];
    const auto& pb = probed.exact.samples[b.first_index + k];
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(pa.p[j], pb.p[j], 1e-12);
  }
}

TEST(SimC4Probe, ImpossibleProbesAreRefused) {
  SimConfig c = probing(1);
  c.c4_lateral = 4e-4;  // below its amplitude: the chord would pass the axis
  auto errors = config_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("c4_lateral"), std::string::npos) << errors[0];
  c = probing(1);
  c.c4_depth = 2e-3;  // below the tip rim's level diameter at 10 deg
  errors = config_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("c4_depth"), std::string::npos) << errors[0];
  c = probing(1);
  c.c4_lateral = 3e-3;  // with the chord, past the rim
  errors = config_errors(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("hole_radius"), std::string::npos) << errors[0];
}

}  // namespace
}  // namespace contactid::sim
