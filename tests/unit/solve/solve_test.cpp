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

// IV against its definition, x = (Z^T A)^-1 Z^T b, solved plainly.
TEST(InstrumentalVariables, MatchesTheDefinition) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g;
  LinearSystem s = random_system(60, 3, rng);
  s.b = s.A * Eigen::Vector3d(0.3, -1.0, 2.0) +
        0.01 * Eigen::VectorXd::NullaryExpr(s.rows(), [&] { return g(rng); });
  s.Z = s.A + 0.01 * Eigen::MatrixXd::NullaryExpr(s.rows(), 3, [&] { return g(rng); });
  SolveOptions o;
  o.estimator = Estimator::iv;
  const Solution sol = solve_system(s, o);
  ASSERT_TRUE(sol.identifiable) << sol.reason;
  const Eigen::VectorXd ref = (s.Z.transpose() * s.A).lu().solve(s.Z.transpose() * s.b);
  EXPECT_LT((sol.x - ref).norm(), 1e-10 * ref.norm());
}

// A smooth regressor measured with noise: LS is attenuated by
// var(noise) / var(regressor), IV with neighbour instruments is not.
TEST(InstrumentalVariables, RemovesTheAttenuationOfNoisyRegressors) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g;
  const int n = 4000;
  const double beta = 2.0, sigma = 0.05;
  LinearSystem s;
  s.A.resize(n, 2);
  s.b.resize(n);
  for (int i = 0; i < n; ++i) {
    const double x = std::sin(0.01 * i);  // smooth: neighbours share it
    s.A(i, 0) = 1.0;
    s.A(i, 1) = x + sigma * g(rng);
    s.b(i) = 0.5 + beta * x + 0.01 * g(rng);
    s.row_kind.push_back(0);
    s.row_sample.push_back(i);
  }
  s.unknowns = {"a", "k"};
  s.Z = s.A;
  for (int i = 1; i + 1 < n; ++i) s.Z.row(i) = 0.5 * (s.A.row(i - 1) + s.A.row(i + 1));
  SolveOptions ls, iv;
  iv.estimator = Estimator::iv;
  const Solution l = solve_system(s, ls), v = solve_system(s, iv);
  ASSERT_TRUE(l.identifiable && v.identifiable);
  const double attenuation = 0.5 / (0.5 + sigma * sigma);  // var(sin) = 1/2
  EXPECT_NEAR(l.x(1), beta * attenuation, 4 * l.std_of(1));
  EXPECT_GT(beta - l.x(1), 3 * l.std_of(1)) << "LS should be visibly attenuated";
  EXPECT_NEAR(v.x(1), beta, 3 * v.std_of(1));
  // The estimated regressor-noise share is the attenuation, sigma^2 / var(x).
  EXPECT_NEAR(v.regressor_noise_share, sigma * sigma / 0.5, 0.3 * sigma * sigma / 0.5);
}

TEST(InstrumentalVariables, DirectionsCarriedByRegressorNoiseAreNotIdentifiable) {
  std::mt19937_64 rng(10);
  std::normal_distribution<double> g;
  LinearSystem s = random_system(100, 3, rng);
  s.b = s.A * Eigen::Vector3d(1, 2, 3);
  // Instruments that share nothing with column 2: all of it is "noise".
  s.Z = s.A;
  s.Z.col(2) = Eigen::VectorXd::NullaryExpr(s.rows(), [&] { return 0.1 * g(rng); });
  const Solution sol = solve_system(s, {});
  EXPECT_FALSE(sol.identifiable);
  EXPECT_NE(sol.reason.find("errors in variables"), std::string::npos) << sol.reason;
  ASSERT_FALSE(sol.unidentifiable.empty());
  EXPECT_NE(sol.unidentifiable[0].find("x2"), std::string::npos) << sol.unidentifiable[0];
}

}  // namespace
}  // namespace contactid
