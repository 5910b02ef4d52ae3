// The generator of the cylinder task against the contact geometry itself,
// written without the plugins' formulas: distances between the cylinder's
// axis and the corner or the edge, and the contact's place on the cylinder.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "contactid/cylsim/cylinder_sim.hpp"

namespace {

using contactid::cylsim::CylinderSimConfig;
using contactid::cylsim::CylinderSimResult;

CylinderSimResult exact_run() {
  CylinderSimConfig c;
  c.cylinder_radius = 0.025;
  c.corner = Eigen::Vector3d(0.3, -0.05, 0.12);
  return contactid::cylsim::simulate_cylinder(c);
}

// Distance from point x to the line through a with unit direction u.
double point_line_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& u) {
  const Eigen::Vector3d d = x - a;
  return (d - d.dot(u) * u).norm();
}

TEST(CylinderGenerator, CornerLiesOnTheSideAtAFixedPlaceAroundTheCylinder) {
  const CylinderSimResult r = exact_run();
  const Eigen::Vector3d C = r.config.corner;
  std::size_t checked = 0;
  Eigen::Vector2d first_uv = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < r.exact.size(); ++i) {
    if (r.exact.labels[i] != "corner") continue;
    const auto m = contactid::to_matrix(r.exact.samples[i]);
    const Eigen::Vector3d axis = m.R().col(2);
    EXPECT_NEAR(point_line_distance(C, m.p(), axis), r.config.cylinder_radius, 1e-12) << i;
    // The corner seen from G: its position around the axis never changes.
    const Eigen::Vector3d in_g = m.R().transpose() * (C - m.p());
    if (checked == 0) first_uv = in_g.head<2>();
    EXPECT_NEAR((in_g.head<2>() - first_uv).norm(), 0.0, 1e-12) << i;
    // Below the axis: the cylinder rests on the corner.
    EXPECT_LT(C.z(), m.p().z() + axis.z() * axis.dot(C - m.p())) << i;
    ++checked;
  }
  EXPECT_EQ(checked, 200u);  // 4 s at 50 Hz
}

TEST(CylinderGenerator, EdgeTouchesTheSideFromBelowAtOneGenerator) {
  const CylinderSimResult r = exact_run();
  const Eigen::Vector3d on_edge = r.config.corner, e_x = Eigen::Vector3d::UnitX();
  std::size_t checked = 0;
  Eigen::Vector3d first_normal_g = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < r.exact.size(); ++i) {
    if (r.exact.labels[i] != "edge") continue;
    const auto m = contactid::to_matrix(r.exact.samples[i]);
    const Eigen::Vector3d axis = m.R().col(2);
    // Distance of two skew lines: along their common normal.
    const Eigen::Vector3d normal = e_x.cross(axis).normalized();
    const double gap = normal.dot(m.p() - on_edge);
    EXPECT_NEAR(std::abs(gap), r.config.cylinder_radius, 1e-12) << i;
    EXPECT_GT(gap * normal.z(), 0.0) << i;  // the axis is above the edge
    // No spin about the axis: the contact stays on one generator.
    const Eigen::Vector3d normal_g = m.R().transpose() * (gap > 0 ? normal : -normal);
    if (checked == 0) first_normal_g = normal_g;
    EXPECT_NEAR((normal_g - first_normal_g).norm(), 0.0, 1e-12) << i;
    ++checked;
  }
  EXPECT_EQ(checked, 200u);
}

TEST(CylinderGenerator, LabelsSegmentsAndNoiseMatchTheConfig) {
  CylinderSimConfig c;
  c.position_noise = 1e-4;
  c.orientation_noise = 1e-3;
  const CylinderSimResult r = contactid::cylsim::simulate_cylinder(c);
  ASSERT_EQ(r.noisy.size(), r.exact.size());
  ASSERT_EQ(r.segments.size(), 5u);
  const char* states[] = {"free", "corner", "free", "edge", "free"};
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(r.segments[k].state, states[k]);
    for (std::size_t i = r.segments[k].first; i <= r.segments[k].last; ++i)
      ASSERT_EQ(r.noisy.labels[i], states[k]) << i;
  }
  EXPECT_EQ(r.segments.back().last + 1, r.noisy.size());
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < r.noisy.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const double d = r.noisy.samples[i].p[a] - r.exact.samples[i].p[a];
      sum_sq += d * d;
    }
  const double std = std::sqrt(sum_sq / (3.0 * static_cast<double>(r.noisy.size())));
  EXPECT_NEAR(std, 1e-4, 1e-5);  // 1653 draws: relative std error ~2%
}

TEST(CylinderGenerator, RefusesABadConfigNamingTheSetting) {
  CylinderSimConfig c;
  c.cylinder_radius = -0.01;
  try {
    contactid::cylsim::simulate_cylinder(c);
    FAIL() << "a negative radius was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cylinder radius"), std::string::npos) << e.what();
  }
}

}  // namespace
