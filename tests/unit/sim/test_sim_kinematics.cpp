#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "contactid/sim/peg_kinematics.hpp"
#include "contactid/sim/profiles.hpp"

namespace contactid::sim {
namespace {

TEST(PegKinematics, OrientationPutsAxisAtTiltAndHeading) {
  for (double psi : {-2.0, 0.0, 0.7, 3.0}) {
    for (double theta : {0.05, 0.3, 1.2}) {
      for (double phi : {0.0, 1.1, -2.5}) {
        const Eigen::Matrix3d R = peg_orientation(psi, theta, phi);
        EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
        EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
        const Eigen::Vector3d d(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi),
                                -std::cos(theta));
        EXPECT_NEAR((R.col(2) - d).norm(), 0.0, 1e-14);
      }
    }
  }
}

TEST(PegKinematics, LowestRimDirectionIsTheLowestOfTheRim) {
  const Eigen::Matrix3d R = peg_orientation(0.4, 0.25, 1.3);
  const Eigen::Vector3d m_low = lowest_rim_direction(R);
  EXPECT_NEAR(m_low.norm(), 1.0, 1e-15);
  EXPECT_EQ(m_low.z(), 0.0);
  const double low = (R * m_low).z();
  for (int k = 0; k < 720; ++k) {
    const double a = k * std::numbers::pi / 360.0;
    EXPECT_GE((R * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)).z(), low - 1e-15);
  }
  // The lowest rim point trails: it lies behind the tip's lead direction.
  EXPECT_LT((R * m_low).head<2>().dot(Eigen::Vector2d(std::cos(0.4), std::sin(0.4))), 0.0);
}

TEST(PegKinematics, ToolPositionInvertsToWorld) {
  const Eigen::Matrix3d R = peg_orientation(1.0, 0.2, 0.3);
  const Eigen::Vector3d q(0.001, -0.002, -0.03), target(0.3, 0.05, 0.05);
  const Eigen::Vector3d p = tool_position(R, 0.1, q, target);
  EXPECT_NEAR((to_world(R, p, 0.1, q) - target).norm(), 0.0, 1e-16);
}

// Independent check of w(theta): walk from H2 along the axis by -w to the
// underside's rim point, cross the tip face to the leading point, and compare
// with the far wall; its height relative to h is 2 (r - R_h cos) / sin.
TEST(PegKinematics, C23AxialOffsetPutsLeadingPointOnFarWall) {
  const double r = 0.005, Rh = 0.0055;
  for (double theta : {0.03, 0.1, 0.2, 0.35}) {
    const double w = c23_axial_offset(r, Rh, theta);
    EXPECT_LT(w, 0.0);
    const Eigen::Vector2d d(std::sin(theta), -std::cos(theta));           // (along u, z)
    const Eigen::Vector2d across_face(std::cos(theta), std::sin(theta));  // low -> high
    const Eigen::Vector2d h2(-Rh, 0.0);
    const Eigen::Vector2d lead = h2 - w * d + 2.0 * r * across_face;
    EXPECT_NEAR(lead.x(), Rh, 1e-15);
    EXPECT_NEAR(lead.y(), 2.0 * (r - Rh * std::cos(theta)) / std::sin(theta), 1e-15);
    EXPECT_EQ(lead.y() < 0.0, theta < max_c23_tilt(r, Rh));
  }
}

TEST(Profiles, MinimumJerkAndBumpEndsAndMiddle) {
  EXPECT_EQ(min_jerk(0.0), 0.0);
  EXPECT_EQ(min_jerk(1.0), 1.0);
  EXPECT_NEAR(min_jerk(0.5), 0.5, 1e-15);
  EXPECT_EQ(min_jerk(-1.0), 0.0);
  EXPECT_EQ(min_jerk(2.0), 1.0);
  EXPECT_EQ(bump(0.0), 0.0);
  EXPECT_EQ(bump(1.0), 0.0);
  EXPECT_NEAR(bump(0.5), 1.0, 1e-15);
  // Zero slope at the ends: the blend joins a resting neighbour smoothly.
  const double e = 1e-4;
  EXPECT_LT(min_jerk(e) / e, 1e-6);
  EXPECT_LT(bump(1.0 - e) / e, 1e-6);
}

}  // namespace
}  // namespace contactid::sim
