// Every contact model with its motion constraint recovers its unknowns to
// 1e-9 relative from exact poses; the fixed-point variants are reported as
// not identifiable when the peg rotates about a single axis.
#include <gtest/gtest.h>

#include "contactid/solve/solve.hpp"
#include "exact_poses.hpp"
#include "peg_support.hpp"

namespace contactid::test {
namespace {

struct Case {
  const char* model;
  const char* motion;
  std::vector<double> values;  // parameters, then every coordinate
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.model << "+" << c.motion; }

class ExactRecovery : public ::testing::TestWithParam<Case> {};

// The solution's value of every unknown against the truth used to build the poses.
void expect_recovered(const BoundContact& c, const std::vector<double>& values, const Solution& s) {
  ASSERT_TRUE(s.identifiable) << s.reason;
  const auto& d = c.descriptor();
  std::size_t i = 0;
  for (; i < c.parameters.size(); ++i)
    EXPECT_NEAR(s.x(static_cast<Eigen::Index>(i)), values[i], 1e-9 * std::abs(values[i]))
        << c.parameters[i];
  for (int j : c.constant_coordinates) {
    const double truth = values[d.parameter_count + j];
    EXPECT_NEAR(s.x(static_cast<Eigen::Index>(i)), truth, 1e-9 * std::abs(truth))
        << d.coordinates[j].name;
    ++i;
  }
  EXPECT_GT(s.r2, 1.0 - 1e-12);
  EXPECT_LT(s.residual_std, 1e-12);
}

TEST_P(ExactRecovery, RecoversEveryUnknownFromGeneralMotion) {
  const Case& k = GetParam();
  StateModel st{"s", {bind("k", k.model, k.motion)}};
  const auto poses = exact_poses(st.contacts[0], k.values, general_rotation, 200);
  ASSERT_EQ(poses.size(), 200u);
  const SegmentPoses seg{poses, 0};
  const Solution s = solve_system(build_state_system(st, {&seg, 1}), {});
  expect_recovered(st.contacts[0], k.values, s);
}

TEST_P(ExactRecovery, MixedLsTlsAgreesOnExactData) {
  const Case& k = GetParam();
  StateModel st{"s", {bind("k", k.model, k.motion)}};
  const auto poses = exact_poses(st.contacts[0], k.values, general_rotation, 200);
  const SegmentPoses seg{poses, 0};
  SolveOptions tls;
  tls.estimator = Estimator::tls;
  expect_recovered(st.contacts[0], k.values, solve_system(build_state_system(st, {&seg, 1}), tls));
}

// Values: r = 5 mm as hypot(u, v) = hypot(3, -4) mm, L = 0.1, h = 0.05; the
// trailing coordinate values are where free coordinates oscillate about.
INSTANTIATE_TEST_SUITE_P(
    AllModels, ExactRecovery,
    ::testing::Values(
        Case{"c1_tangent", "fixed_in_object", {0.005, 0.1, 0.05, 0.3, 0.05}},
        Case{"c1_fixed", "fixed_in_object", {0.1, 0.05, 0.003, -0.004, 0.3, 0.05}},
        Case{"c2_tangent", "pivot_on_edge", {0.005, 0.05, -0.01, 0.2945, 0.05}},
        Case{"c2_fixed", "pivot_on_edge", {0.05, 0.003, -0.004, -0.01, 0.2945, 0.05}},
        Case{"c3_tangent", "slide_along_axis", {0.005, 0.1, 0.3055, 0.05, 0.045}},
        Case{"c3_fixed", "slide_along_axis", {0.1, 0.003, -0.004, 0.3055, 0.05, 0.045}}),
    [](const auto& info) { return std::string(info.param.model); });

TEST(ExactRecovery, FixedPointRadiusIsDerivedExactly) {
  StateModel st{"c1", {bind("c1", "c1_fixed", "fixed_in_object")}};
  const std::vector<double> v{0.1, 0.05, 0.003, -0.004, 0.3, 0.05};
  const auto poses = exact_poses(st.contacts[0], v, general_rotation, 200);
  const SegmentPoses seg{poses, 0};
  const Solution s = solve_system(build_state_system(st, {&seg, 1}), {});
  ASSERT_TRUE(s.identifiable);
  std::vector<double> values(1), jac(6);
  std::vector<double> coords{s.x(2), s.x(3), NAN, NAN};
  st.contacts[0].model->derive(std::vector<double>{s.x(0), s.x(1)}, coords, values, jac);
  EXPECT_NEAR(values[0], 0.005, 0.005 * 1e-9);
}

class SingleAxis : public ::testing::TestWithParam<Case> {};

TEST_P(SingleAxis, FixedPointVariantIsNotIdentifiable) {
  const Case& k = GetParam();
  StateModel st{"s", {bind("k", k.model, k.motion)}};
  const auto poses = exact_poses(st.contacts[0], k.values, single_axis_rotation, 200);
  ASSERT_EQ(poses.size(), 200u);  // rank deficient for the motion, not for want of rows
  const SegmentPoses seg{poses, 0};
  const Solution s = solve_system(build_state_system(st, {&seg, 1}), {});
  EXPECT_FALSE(s.identifiable);
  EXPECT_NE(s.reason.find("rank deficient"), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find("condition number"), std::string::npos) << s.reason;
  ASSERT_FALSE(s.unidentifiable.empty());
  // The confounded direction involves the contact offset on the peg.
  bool names_offset = false;
  for (const auto& d : s.unidentifiable)
    names_offset |= d.find("k.u") != std::string::npos || d.find("k.v") != std::string::npos;
  EXPECT_TRUE(names_offset) << s.unidentifiable.front();
  EXPECT_EQ(s.x.size(), 0) << "no numbers for a rank-deficient problem";
}

INSTANTIATE_TEST_SUITE_P(
    FixedPoint, SingleAxis,
    ::testing::Values(
        Case{"c1_fixed", "fixed_in_object", {0.1, 0.05, 0.003, -0.004, 0.3, 0.05}},
        Case{"c2_fixed", "pivot_on_edge", {0.05, 0.003, -0.004, -0.01, 0.2945, 0.05}},
        Case{"c3_fixed", "slide_along_axis", {0.1, 0.003, -0.004, 0.3055, 0.05, 0.045}}),
    [](const auto& info) { return std::string(info.param.model); });

TEST(RowCounts, FollowFromTheFreeDirections) {
  EXPECT_EQ(bind("a", "c1_tangent", "fixed_in_object").rows_per_sample(), 1);
  EXPECT_EQ(bind("a", "c1_fixed", "fixed_in_object").rows_per_sample(), 1);
  EXPECT_EQ(bind("a", "c2_tangent", "pivot_on_edge").rows_per_sample(), 2);
  EXPECT_EQ(bind("a", "c2_fixed", "pivot_on_edge").rows_per_sample(), 2);
  EXPECT_EQ(bind("a", "c3_tangent", "slide_along_axis").rows_per_sample(), 2);
  EXPECT_EQ(bind("a", "c3_fixed", "slide_along_axis").rows_per_sample(), 2);
}

TEST(RowCounts, MotionThatFreesEverythingIsRefused) {
  // c3 with the c1 motion: x, y, z all free, no rows left.
  try {
    bind("c3", "c3_tangent", "fixed_in_object");
    FAIL() << "expected PluginError";
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("gives no constraint rows"), std::string::npos);
  }
}

}  // namespace
}  // namespace contactid::test
