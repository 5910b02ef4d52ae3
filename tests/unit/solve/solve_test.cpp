// The linear solvers against from-scratch references and Monte Carlo.
#include "contactid/solve/solve.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <random>

namespace contactid {
namespace {

// Rows in pairs (two kinds per sample), first column exact (constant 1).
LinearSystem random_system(int samples, int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  LinearSystem s;
  s.A.resize(2 * samples, n);
  s.b.resize(2 * samples);
  for (int i = 0; i < 2 * samples; ++i) {
    s.A(i, 0) = 1.0;
    for (int j = 1; j < n; ++j) s.A(i, j) = g(rng);
    s.row_kind.push_back(i % 2);
    s.row_sample.push_back(i / 2);
  }
  for (int j = 0; j < n; ++j) s.unknowns.push_back("x" + std::to_string(j));
  return s;
}

TEST(LeastSquares, ExactSystemIsSolvedExactly) {
  std::mt19937_64 rng(1);
  LinearSystem s = random_system(40, 4, rng);
  const Eigen::Vector4d x(0.05, -1.5, 2.0, 0.3);
  s.b = s.A * x;
  const Solution sol = solve_system(s, {});
  ASSERT_TRUE(sol.identifiable);
  EXPECT_LT((sol.x - x).norm(), 1e-12);
  EXPECT_NEAR(sol.r2, 1.0, 1e-14);
}

// Reference mixed LS-TLS, written from the definition: eliminate the exact
// columns by projection, TLS (Eckart-Young) on what is left, back-substitute.
Eigen::VectorXd reference_mixed_tls(const LinearSystem& s, int exact_count) {
  const Eigen::MatrixXd A1 = s.A.leftCols(exact_count), A2 = s.A.rightCols(s.cols() - exact_count);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(s.rows(), s.rows());
  if (exact_count > 0) P -= A1 * (A1.transpose() * A1).inverse() * A1.transpose();
  Eigen::MatrixXd C(s.rows(), A2.cols() + 1);
  C << P * A2, P * s.b;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeThinV);
  const Eigen::VectorXd v = svd.matrixV().col(C.cols() - 1);
  const Eigen::VectorXd x2 = -v.head(A2.cols()) / v(A2.cols());
  Eigen::VectorXd x(s.cols());
  x.tail(A2.cols()) = x2;
  if (exact_count > 0)
    x.head(exact_count) = (A1.transpose() * A1).inverse() * A1.transpose() * (s.b - A2 * x2);
  return x;
}

TEST(MixedLsTls, MatchesTheReferenceOnNoisyData) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g;
  LinearSystem s = random_system(60, 4, rng);
  const Eigen::Vector4d x(0.05, -1.5, 2.0, 0.3);
  s.b = s.A * x;
  for (Eigen::Index i = 0; i < s.rows(); ++i) {
    s.b(i) += 0.01 * g(rng);
    for (int j = 1; j < 4; ++j) s.A(i, j) += 0.01 * g(rng);
  }
  EXPECT_EQ(exact_columns(s), (std::vector<bool>{true, false, false, false}));
  SolveOptions o;
  o.estimator = Estimator::tls;
  const Solution sol = solve_system(s, o);
  ASSERT_TRUE(sol.identifiable);
  const Eigen::VectorXd ref = reference_mixed_tls(s, 1);
  EXPECT_LT((sol.x - ref).norm(), 1e-9 * ref.norm());
  // And it differs from plain LS, so the test would notice LS in its place.
  EXPECT_GT((solve_system(s, {}).x - ref).norm(), 1e-6);
}

TEST(MixedLsTls, PureTlsWhenNoColumnIsExact) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  LinearSystem s = random_system(50, 3, rng);
  s.A.col(0) = Eigen::VectorXd::NullaryExpr(s.rows(), [&] { return 1.0 + 0.1 * g(rng); });
  s.b = s.A * Eigen::Vector3d(1, 2, 3) +
        0.05 * Eigen::VectorXd::NullaryExpr(s.rows(), [&] { return g(rng); });
  SolveOptions o;
  o.estimator = Estimator::tls;
  const Solution sol = solve_system(s, o);
  const Eigen::VectorXd ref = reference_mixed_tls(s, 0);
  EXPECT_LT((sol.x - ref).norm(), 1e-9 * ref.norm());
}

TEST(R2, IsCentredPerRowKind) {
  LinearSystem s;
  s.A.resize(6, 1);
  s.b.resize(6);
  // Two kinds with very different offsets: a common mean would count the
  // offset as "explained" variance.
  const double bx[3] = {10.0, 10.1, 9.9}, by[3] = {-5.0, -5.2, -4.8};
  for (int i = 0; i < 3; ++i) {
    s.A(2 * i, 0) = bx[i];
    s.b(2 * i) = bx[i] + 0.01 * (i - 1);
    s.A(2 * i + 1, 0) = by[i];
    s.b(2 * i + 1) = by[i];
    s.row_kind.insert(s.row_kind.end(), {0, 1});
    s.row_sample.insert(s.row_sample.end(), {i, i});
  }
  s.unknowns = {"k"};
  const Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
  double sst = 0, ssr = 0;
  for (int i = 0; i < 6; ++i) {
    const double mean =
        (i % 2 == 0) ? (s.b(0) + s.b(2) + s.b(4)) / 3 : (s.b(1) + s.b(3) + s.b(5)) / 3;
    sst += (s.b(i) - mean) * (s.b(i) - mean);
    ssr += (s.b(i) - s.A(i, 0)) * (s.b(i) - s.A(i, 0));
  }
  EXPECT_NEAR(centred_r2(s, x), 1 - ssr / sst, 1e-14);
}

TEST(Identifiability, DuplicatedColumnIsNamed) {
  std::mt19937_64 rng(4);
  LinearSystem s = random_system(30, 3, rng);
  s.A.col(2) = s.A.col(1);
  s.b = s.A * Eigen::Vector3d(1, 2, 3);
  const Solution sol = solve_system(s, {});
  EXPECT_FALSE(sol.identifiable);
  ASSERT_EQ(sol.unidentifiable.size(), 1u);
  EXPECT_NE(sol.unidentifiable[0].find("x1"), std::string::npos);
  EXPECT_NE(sol.unidentifiable[0].find("x2"), std::string::npos);
  EXPECT_NE(sol.reason.find("condition number"), std::string::npos);
}

TEST(Identifiability, ColumnOfRoundingNoiseIsCaughtBeforeScaling) {
  // DESIGN.md section 3: a column that is zero up to rounding, scaled to unit
  // norm, looks independent; the unscaled singular values show the truth.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  LinearSystem s = random_system(30, 3, rng);
  for (Eigen::Index i = 0; i < s.rows(); ++i) s.A(i, 2) = 1e-17 * g(rng);
  s.b = s.A * Eigen::Vector3d(1, 2, 3);
  const Solution sol = solve_system(s, {});
  EXPECT_FALSE(sol.identifiable);
  ASSERT_FALSE(sol.unidentifiable.empty());
  EXPECT_EQ(sol.unidentifiable[0], "1*x2");
  EXPECT_LT(sol.condition_number, 100.0) << "scaled condition alone would have passed it";
}

TEST(Identifiability, HugeStdIsNotIdentifiable) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> g;
  LinearSystem s = random_system(30, 2, rng);
  s.A.col(1) *= 1e-4;
  s.b = s.A * Eigen::Vector2d(1, 2) +
        0.1 * Eigen::VectorXd::NullaryExpr(s.rows(), [&] { return g(rng); });
  SolveOptions o;
  o.max_std = 1.0;
  const Solution sol = solve_system(s, o);
  EXPECT_FALSE(sol.identifiable);
  EXPECT_NE(sol.reason.find("max_std"), std::string::npos);
}

TEST(Covariance, ClusterRobustMatchesMonteCarloWithCorrelatedHeteroscedasticRows) {
  // Each sample's two rows share a noise term and the variance grows along
  // the trajectory: the classical s^2 (A^T A)^-1 is wrong here, the clustered
  // sandwich is not.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  LinearSystem s = random_system(150, 3, rng);
  const Eigen::Vector3d x(0.5, -1.0, 2.0);
  const int trials = 2000;
  Eigen::MatrixXd est(trials, 3);
  Eigen::Vector3d mean_var = Eigen::Vector3d::Zero();
  for (int k = 0; k < trials; ++k) {
    s.b = s.A * x;
    for (int i = 0; i < 150; ++i) {
      const double scale = 0.01 * (1.0 + 2.0 * i / 150.0);
      const double common = g(rng);
      s.b(2 * i) += scale * (common + 0.3 * g(rng));
      s.b(2 * i + 1) += scale * (common + 0.3 * g(rng));
    }
    const Solution sol = solve_system(s, {});
    ASSERT_EQ(sol.covariance_method, "cluster-robust");
    est.row(k) = sol.x.transpose();
    mean_var += sol.covariance.diagonal() / trials;
  }
  const Eigen::RowVector3d mean = est.colwise().mean();
  for (int j = 0; j < 3; ++j) {
    const double emp = (est.col(j).array() - mean(j)).square().sum() / (trials - 1);
    EXPECT_NEAR(std::sqrt(mean_var(j) / emp), 1.0, 0.1) << "column " << j;
  }
}

}  // namespace
}  // namespace contactid
