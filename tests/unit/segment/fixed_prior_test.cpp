// split_fixed: which unknowns are held, and that the prior rows carry the
// inverse of the held values' covariance (R^T R = [0 0; 0 C^-1]).
#include "contactid/segment/fixed_prior.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace contactid {
namespace {

const std::vector<std::string> kUnknowns = {"peg_radius", "surface_height", "rim_x", "rim_y"};

FixedValues held_radius_and_height() {
  FixedValues f;
  f.values = {{"peg_radius", 0.005}, {"surface_height", 0.05}, {"rim_x", 0.3}};
  f.covariance["peg_radius"] = {{"peg_radius", 4e-10}, {"surface_height", 1e-10}};
  f.covariance["surface_height"] = {{"peg_radius", 1e-10}, {"surface_height", 9e-10}};
  return f;
}

TEST(FixedPrior, HoldsTheNamedUnknownsAmongTheFixableOnly) {
  const FixedSplit s = split_fixed(kUnknowns, held_radius_and_height(), 2);
  EXPECT_EQ(s.fixed, (std::vector<Eigen::Index>{0, 1}));
  EXPECT_EQ(s.free, (std::vector<Eigen::Index>{2, 3}));  // rim_x is named but not fixable
  ASSERT_EQ(s.fixed_values.size(), 2);
  EXPECT_EQ(s.fixed_values(0), 0.005);
  EXPECT_EQ(s.fixed_values(1), 0.05);
  EXPECT_EQ(split_fixed(kUnknowns, held_radius_and_height(), 4).fixed,
            (std::vector<Eigen::Index>{0, 1, 2}));
}

TEST(FixedPrior, ItsRowsWhitenTheHeldValuesByTheirCovariance) {
  const FixedSplit s = split_fixed(kUnknowns, held_radius_and_height(), 2);
  ASSERT_EQ(s.prior.rows(), 2);
  ASSERT_EQ(s.prior.cols(), 4);  // [free | fixed]
  EXPECT_EQ(s.prior.leftCols(2).norm(), 0.0);
  Eigen::Matrix2d C;
  C << 4e-10, 1e-10, 1e-10, 9e-10;
  const Eigen::Matrix2d information = s.prior.rightCols(2).transpose() * s.prior.rightCols(2);
  EXPECT_LT((information * C - Eigen::Matrix2d::Identity()).norm(), 1e-12);
}

TEST(FixedPrior, NoRowsWithoutAPositiveDefiniteCovariance) {
  FixedValues f = held_radius_and_height();
  f.covariance.erase("surface_height");  // its variance is then 0
  const FixedSplit s = split_fixed(kUnknowns, f, 2);
  EXPECT_EQ(s.fixed.size(), 2u);
  EXPECT_EQ(s.prior.size(), 0);
  EXPECT_EQ(split_fixed(kUnknowns, FixedValues{}, 4).prior.size(), 0);
  EXPECT_EQ(split_fixed(kUnknowns, FixedValues{}, 4).free.size(), 4u);
}

}  // namespace
}  // namespace contactid
