// The one-sided Jacobi singular values (small_svd.hpp) against matrices whose
// singular values are known by construction (U diag(s) V^T with random
// orthogonal U and V), against Eigen's JacobiSVD as the oracle on triangles
// like the window fits', and at the edges: zero, rank deficient, 1 x 1,
// extreme scales, non-finite entries, sizes out of range.
#include "contactid/window/small_svd.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>

namespace contactid {
namespace {

using window::condition_number;
using window::small_singular_values;

constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::MatrixXd random_orthogonal(Eigen::Index k, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd g(k, k);
  for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = normal(rng);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(g).householderQ();
}

// Every SVD computed in floating point is exact for a matrix within about
// eps |A| of the input, so each singular value is within c eps s_max of the
// true one (Weyl). That is the bar, with c = 8 k: Eigen's own meets it too.
double norm_bound(Eigen::Index k, double largest) { return 8.0 * k * kEps * largest; }

TEST(SmallSvd, KnownSingularValuesAreRecoveredAtEverySize) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> exponent(-8.0, 0.0);
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Index k = 1 + trial % static_cast<int>(window::kMaxUnknowns);
    Eigen::VectorXd s(k);
    for (Eigen::Index i = 0; i < k; ++i) s(i) = std::pow(10.0, exponent(rng));
    std::sort(s.data(), s.data() + k, std::greater<>());
    const Eigen::MatrixXd A =
        random_orthogonal(k, rng) * s.asDiagonal() * random_orthogonal(k, rng).transpose();
    int sweeps = -2;
    const window::SingularValueVector got = small_singular_values(A, &sweeps);
    ASSERT_EQ(got.size(), k);
    // The Jacobi path itself, not Eigen's fallback behind it (dense
    // matrices with values over 8 decades take up to ~13 sweeps).
    EXPECT_GE(sweeps, 1);
    EXPECT_LE(sweeps, 20);
    for (Eigen::Index i = 0; i < k; ++i) {
      EXPECT_LE(std::abs(got(i) - s(i)), norm_bound(k, s(0))) << "k " << k << " value " << i;
      worst = std::max(worst, std::abs(got(i) - s(i)) / (kEps * s(0)));
    }
  }
  std::cout << "[ SmallSvd ] largest error over 300 matrices: " << worst << " eps s_max\n";
}

TEST(SmallSvd, WellConditionedValuesAreRelativelyAccurate) {
  // Below cond 1e3, the window fits' usual range, every value to 1e-12 relative.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> exponent(-3.0, 0.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Index k = 2 + trial % 7;
    Eigen::VectorXd s(k);
    for (Eigen::Index i = 0; i < k; ++i) s(i) = std::pow(10.0, exponent(rng));
    std::sort(s.data(), s.data() + k, std::greater<>());
    const Eigen::MatrixXd A =
        random_orthogonal(k, rng) * s.asDiagonal() * random_orthogonal(k, rng).transpose();
    const window::SingularValueVector got = small_singular_values(A);
    for (Eigen::Index i = 0; i < k; ++i) EXPECT_NEAR(got(i) / s(i), 1.0, 1e-12);
    EXPECT_NEAR(condition_number(A) / (s(0) / s(k - 1)), 1.0, 1e-12);
  }
}

TEST(SmallSvd, AgreesWithEigenOnColumnScaledTriangles) {
  // The window fits' matrices: the triangle of a tall block of rows whose
  // columns are correlated and of unequal size, then scaled to unit columns.
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  double worst_condition = 0.0;
  int most_sweeps = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Index k = 1 + trial % 12, m = 3 * k;
    Eigen::MatrixXd rows(m, k);
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < k; ++j)
        rows(i, j) = normal(rng) * std::pow(10.0, -0.4 * j) + (j > 0 ? 0.9 * rows(i, j - 1) : 0.0);
    Eigen::MatrixXd T = Eigen::HouseholderQR<Eigen::MatrixXd>(rows)
                            .matrixQR()
                            .topRows(k)
                            .triangularView<Eigen::Upper>();
    for (Eigen::Index j = 0; j < k; ++j) T.col(j) /= T.col(j).norm();
    const Eigen::VectorXd ref = Eigen::JacobiSVD<Eigen::MatrixXd>(T).singularValues();
    int sweeps = -2;
    const window::SingularValueVector got = small_singular_values(T, &sweeps);
    EXPECT_GE(sweeps, 1);
    EXPECT_LE(sweeps, 12);
    most_sweeps = std::max(most_sweeps, sweeps);
    for (Eigen::Index i = 0; i < k; ++i)
      EXPECT_LE(std::abs(got(i) - ref(i)), norm_bound(k, ref(0))) << "k " << k;
    const double reference_condition = ref(0) / ref(k - 1);
    // The condition to eps times itself, as any backward-stable SVD gives it.
    EXPECT_LE(std::abs(condition_number(T) - reference_condition) / reference_condition,
              16.0 * k * kEps * reference_condition)
        << "k " << k;
    worst_condition = std::max(worst_condition, reference_condition);
  }
  EXPECT_GT(worst_condition, 1e4);  // the set reaches the ill-conditioned windows
  std::cout << "[ SmallSvd ] largest condition " << worst_condition << ", most sweeps "
            << most_sweeps << "\n";
}

TEST(SmallSvd, EdgeCases) {
  EXPECT_EQ(small_singular_values(Eigen::MatrixXd::Zero(0, 0)).size(), 0);
  EXPECT_EQ(condition_number(Eigen::MatrixXd::Zero(0, 0)), 1.0);
  EXPECT_EQ(small_singular_values(Eigen::MatrixXd::Zero(4, 4)), Eigen::VectorXd::Zero(4));
  EXPECT_EQ(condition_number(Eigen::MatrixXd::Zero(4, 4)), std::numeric_limits<double>::infinity());

  Eigen::MatrixXd one(1, 1);
  one << -3.5;
  EXPECT_EQ(small_singular_values(one)(0), 3.5);

  // Diagonal: exact, sorted.
  Eigen::MatrixXd d = Eigen::Vector4d(2.0, -8.0, 0.5, 1.0).asDiagonal();
  EXPECT_EQ(small_singular_values(d), Eigen::Vector4d(8.0, 2.0, 1.0, 0.5));

  // A zero row: rank deficient, s_min exactly 0, condition infinite.
  Eigen::MatrixXd deficient = Eigen::MatrixXd::Random(5, 5);
  deficient.row(2).setZero();
  EXPECT_EQ(small_singular_values(deficient)(4), 0.0);
  EXPECT_EQ(condition_number(deficient), std::numeric_limits<double>::infinity());

  // Scale invariance at the ends of the range: no overflow or underflow.
  const Eigen::MatrixXd base = Eigen::MatrixXd::Random(6, 6);
  const double cond = condition_number(base);
  for (double scale : {1e-300, 1e-150, 1e150, 1e300})
    EXPECT_NEAR(condition_number(base * scale) / cond, 1.0, 1e-13) << scale;

  Eigen::MatrixXd bad = Eigen::MatrixXd::Identity(3, 3);
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(condition_number(bad)));
  EXPECT_TRUE(std::isnan(small_singular_values(bad)(0)));
  bad(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(condition_number(bad)));

  EXPECT_THROW(small_singular_values(Eigen::MatrixXd::Zero(3, 4)), std::invalid_argument);
  EXPECT_THROW(small_singular_values(Eigen::MatrixXd::Identity(16, 16)), std::invalid_argument);
  EXPECT_THROW(condition_number(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
}

TEST(SmallSvd, LargerMatricesGoToEigen) {
  std::mt19937 rng(9);
  Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(20, 10.0, 0.1);
  const Eigen::MatrixXd A =
      random_orthogonal(20, rng) * s.asDiagonal() * random_orthogonal(20, rng).transpose();
  EXPECT_NEAR(condition_number(A) / 100.0, 1.0, 1e-12);
}

}  // namespace
}  // namespace contactid
