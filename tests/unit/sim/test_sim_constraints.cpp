// Exact mode: every contact sample satisfies its phase's kinematic constraint
// to rounding, read back from the emitted quaternions and positions.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "contactid/sim/simulate.hpp"
#include "sim_test_helpers.hpp"

namespace contactid::sim {
namespace {

constexpr double kTol = 1e-12;

struct Counts {
  int c1 = 0, c2 = 0, c23 = 0;
};

Counts check_constraints(const SimConfig& c) {
  const SimResult r = simulate(c);
  const auto insertion = test::insertion_per_sample(r);
  const Eigen::Vector2d centre(c.hole_center_x, c.hole_center_y);
  Counts n;
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    const std::string& label = r.trajectory.labels[i];
    if (label == "free") continue;
    SCOPED_TRACE("sample " + std::to_string(i) + " label " + label);
    const auto g = test::geometry_of(r.trajectory.samples[i], c);
    const InsertionGeometry& ins = r.truth.insertions.at(insertion[i]);
    if (label == "c1") {
      ++n.c1;
      EXPECT_NEAR(g.lowest.z(), c.surface_height, kTol);
      EXPECT_GE((g.lowest.head<2>() - centre).norm(), c.hole_radius - kTol);
      continue;
    }
    // c2 and c23: H2 on the underside generator, above the tip face.
    const Eigen::Vector3d rel = ins.near_rim - g.lowest;
    const double w = rel.dot(g.axis);
    EXPECT_LT((rel - w * g.axis).norm(), kTol);
    EXPECT_LE(w, kTol);
    const double lead_radius = (g.leading.head<2>() - centre).norm();
    if (label == "c2") {
      ++n.c2;
      // Not through the far wall while below the surface.
      if (g.leading.z() < c.surface_height) {
        EXPECT_LE(lead_radius, c.hole_radius + kTol);
      }
    } else {
      ++n.c23;
      EXPECT_EQ(label, "c23");
      EXPECT_NEAR(lead_radius, c.hole_radius, kTol);
      EXPECT_LT((g.leading.head<2>() - ins.far_wall).norm(), kTol);
      EXPECT_LT(g.leading.z(), c.surface_height);
    }
  }
  return n;
}

TEST(SimConstraints, DefaultInsertionIsExact) {
  const Counts n = check_constraints(SimConfig{});
  EXPECT_EQ(n.c1, 150);
  EXPECT_EQ(n.c2, 100);
  EXPECT_EQ(n.c23, 150);
}

TEST(SimConstraints, SeveralInsertionsFromDifferentHeadingsAreExact) {
  SimConfig c;
  c.insertions = 3;
  c.heading = 0.3;
  c.rate = 200.0;
  const Counts n = check_constraints(c);
  EXPECT_EQ(n.c1, 3 * 600);
  EXPECT_EQ(n.c23, 3 * 600);
  const SimResult r = simulate(c);
  ASSERT_EQ(r.truth.insertions.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const auto& ins = r.truth.insertions[k];
    EXPECT_NEAR(ins.heading, 0.3 + k * 120.0 * kDeg, 1e-15);
    const Eigen::Vector2d centre(c.hole_center_x, c.hole_center_y);
    EXPECT_NEAR((ins.near_rim.head<2>() - centre).norm(), c.hole_radius, 1e-15);
    EXPECT_NEAR((ins.far_wall - centre).norm(), c.hole_radius, 1e-15);
    EXPECT_NEAR((ins.far_wall + ins.near_rim.head<2>()).norm(), 2.0 * centre.norm(), 1e-15);
  }
}

TEST(SimConstraints, SpinMovesTheRimPointOnThePegAndKeepsTangency) {
  SimConfig c;
  c.spin_rate = 20.0 * kDeg;
  c.spin_in_c1 = true;
  check_constraints(c);
  // The constraint points really move on the peg: m_low turns by the spin.
  const SimResult r = simulate(c);
  const auto& seg = r.truth.segments;
  const auto& c2 = seg.at(2);
  const auto& c23 = seg.at(3);
  ASSERT_EQ(c2.state, "c2");
  ASSERT_EQ(c23.state, "c23");
  const auto a = test::geometry_of(r.trajectory.samples[c23.first_index], c).m_low;
  const auto b = test::geometry_of(r.trajectory.samples[c23.last_index], c).m_low;
  const double turned = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  // phi enters as Rz(phi) on the right, so m_low turns by -spin * elapsed.
  const double elapsed = (c23.last_index - c23.first_index) / c.rate;
  EXPECT_NEAR(turned, -c.spin_rate * elapsed, 1e-9);
}

TEST(SimConstraints, TightAndWideClearancesAreExact) {
  SimConfig tight;
  tight.hole_radius = tight.peg_radius * 1.001;  // limits theta23 and B2
  tight.end_tilt = 0.5 * kDeg;
  check_constraints(tight);
  SimConfig wide;
  wide.hole_radius = wide.peg_radius * 1.5;
  wide.c23_start_tilt = 60.0 * kDeg;  // limited to 0.9 acos(r / R_h)
  wide.lateral_wiggle = -0.004;
  check_constraints(wide);
}

TEST(SimConstraints, EffectiveLimitsFollowTheClearance) {
  SimConfig c;
  c.hole_radius = c.peg_radius * 1.001;
  EXPECT_NEAR(effective_c23_start_tilt(c), 0.9 * std::acos(1.0 / 1.001), 1e-12);
  EXPECT_NEAR(effective_c2_heading_amplitude(c), 0.9 * std::acos(1.0 / 1.001), 1e-12);
  EXPECT_EQ(effective_c23_start_tilt(SimConfig{}), 12.0 * kDeg);
  EXPECT_EQ(effective_c2_heading_amplitude(SimConfig{}), 5.0 * kDeg);
}

}  // namespace
}  // namespace contactid::sim
