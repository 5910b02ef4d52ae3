// The generic null-space rows reproduce the corrected equations of the paper
// (DESIGN.md section 3): (12) for contact 1 and (14) for contact 3, up to the
// sign and order of the rows.
#include <gtest/gtest.h>

#include "exact_poses.hpp"
#include "peg_support.hpp"

namespace contactid::test {
namespace {

TEST(PaperRows, Contact1IsEquation12) {
  const BoundContact c = bind("c1", "c1_tangent", "fixed_in_object");
  for (double t : {0.0, 0.4, 1.1}) {
    const PoseMatrix pose = to_matrix(make_sample(t, general_rotation(t), {0.31, 0.07, 0.2}));
    ContactRows rows;
    contact_rows(c, pose, rows);
    ASSERT_EQ(rows.count, 1);
    const auto& a = pose.rotation;
    const double s = std::hypot(a[6], a[7]);
    // a34 = h + s r - a33 L  <=>  [s, -a33, 1] (r, L, h) = a34, up to a common sign.
    const double sign = rows.b(0) / pose.position[2];
    EXPECT_NEAR(std::abs(sign), 1.0, 1e-14);
    EXPECT_NEAR(rows.a(0, 0), sign * s, 1e-14);
    EXPECT_NEAR(rows.a(0, 1), -sign * a[8], 1e-14);
    EXPECT_NEAR(rows.a(0, 2), sign * 1.0, 1e-14);
  }
}

TEST(PaperRows, Contact3IsEquation14) {
  const BoundContact c = bind("c3", "c3_tangent", "slide_along_axis");
  const double t = 0.7;
  const PoseMatrix pose = to_matrix(make_sample(t, general_rotation(t), {0.31, 0.07, 0.2}));
  ContactRows rows;
  contact_rows(c, pose, rows);
  ASSERT_EQ(rows.count, 2);
  const auto& a = pose.rotation;
  const double s = std::hypot(a[6], a[7]);
  const double ca = a[6] / s, sa = a[7] / s;  // the leading point: +(a31, a32)/s
  // a14 = Hx - (a11 cos + a12 sin) r - a13 L;  a24 likewise; columns (r, L, Hx, Hy).
  for (int row = 0; row < 2; ++row) {
    const double sign = rows.b(row) / pose.position[row];
    EXPECT_NEAR(std::abs(sign), 1.0, 1e-14);
    EXPECT_NEAR(rows.a(row, 0), -sign * (a[3 * row] * ca + a[3 * row + 1] * sa), 1e-14);
    EXPECT_NEAR(rows.a(row, 1), -sign * a[3 * row + 2], 1e-14);
    EXPECT_NEAR(rows.a(row, 2), sign * (row == 0), 1e-14);
    EXPECT_NEAR(rows.a(row, 3), sign * (row == 1), 1e-14);
  }
}

}  // namespace
}  // namespace contactid::test
