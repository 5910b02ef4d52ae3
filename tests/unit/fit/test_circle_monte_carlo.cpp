// Noisy Monte Carlo with fixed seeds: the geometric fit attains the KCR bound and reports it
// honestly; Kasa shows its documented bias on a partial arc while Hyper does not.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <vector>

#include "circle_samples.hpp"
#include "contactid/fit/circle_fit.hpp"

namespace contactid {
namespace {

// Sample second moment about the truth of a set of parameter errors.
struct ErrorMoments {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean_sum = Eigen::Vector3d::Zero();
  int n = 0;
  void add(const Eigen::Vector3d& e) {
    sum += e * e.transpose();
    mean_sum += e;
    ++n;
  }
  Eigen::Matrix3d mse() const { return sum / n; }
  Eigen::Vector3d mean() const { return mean_sum / n; }
};

// mean(e^T K^-1 e) / 3: 1 for an estimator that attains the bound K (chi-square with 3 dof),
// with a sampling std of sqrt(2 / (3 n)).
double normalized_mse(const Eigen::Matrix3d& mse, const Eigen::Matrix3d& bound) {
  return (bound.ldlt().solve(mse)).trace() / 3.0;
}

TEST(CircleFitMonteCarlo, GeometricCovarianceMatchesKcrAndEmpiricalScatter) {
  // Quarter arc, small noise (sigma / R = 1e-3): the bias terms are ~1e-6 of the variance, so
  // the geometric fit's covariance is the KCR bound to first order.
  const Circle truth{Eigen::Vector2d(0.45, -0.12), 0.0125};
  const double sigma = 1.25e-5;
  const auto exact = test::arc_points(truth, 90.0, 30);
  const Eigen::Matrix3d kcr = circle_kcr_bound(exact, truth, sigma);

  std::mt19937_64 rng(20240611);
  const int trials = 2000;
  ErrorMoments errors;
  Eigen::Matrix3d reported_sum = Eigen::Matrix3d::Zero();
  double rms2_sum = 0.0;
  for (int t = 0; t < trials; ++t) {
    const CircleFitResult r = fit_circle(test::add_noise(exact, sigma, rng));
    errors.add(test::params(r) - test::params(truth));
    reported_sum += r.covariance;
    rms2_sum += r.rms * r.rms;
  }
  const Eigen::Matrix3d empirical = errors.mse();
  const Eigen::Matrix3d reported = reported_sum / trials;

  // Sampling std of this statistic at 2000 trials is 1.8%.
  EXPECT_NEAR(normalized_mse(empirical, kcr), 1.0, 0.06);
  for (int k = 0; k < 3; ++k) {
    // Each variance has a sampling std of sqrt(2 / 2000) = 3.2%.
    EXPECT_NEAR(empirical(k, k) / kcr(k, k), 1.0, 0.10) << "parameter " << k;
    EXPECT_NEAR(reported(k, k) / empirical(k, k), 1.0, 0.30) << "parameter " << k;
    EXPECT_NEAR(reported(k, k) / kcr(k, k), 1.0, 0.05) << "parameter " << k;
  }
  // The off-diagonal structure matters on partial arcs (the radius and the centre's offset
  // towards the arc are strongly correlated); compare correlations.
  const auto corr = [](const Eigen::Matrix3d& c, int i, int j) {
    return c(i, j) / std::sqrt(c(i, i) * c(j, j));
  };
  EXPECT_NEAR(corr(empirical, 0, 2), corr(kcr, 0, 2), 0.05);
  EXPECT_NEAR(corr(empirical, 1, 2), corr(kcr, 1, 2), 0.05);
  EXPECT_NEAR(corr(reported, 0, 2), corr(kcr, 0, 2), 0.01);
  // E[SSR] = (m - 3) sigma^2 for a fit with 3 parameters.
  EXPECT_NEAR(rms2_sum / trials / (sigma * sigma), 27.0 / 30.0, 0.03);
}

TEST(CircleFitMonteCarlo, WhitenedCovarianceMatchesEmpiricalScatter) {
  const Circle truth{Eigen::Vector2d(-0.3, 0.2), 0.008};
  const double sigma = 1e-5;
  const auto exact = test::arc_points(truth, 60.0, 20);
  CircleFitOptions opt;
  opt.point_std = sigma;

  std::mt19937_64 rng(77);
  ErrorMoments errors;
  Eigen::Matrix3d reported_sum = Eigen::Matrix3d::Zero();
  const int trials = 500;
  for (int t = 0; t < trials; ++t) {
    const CircleFitResult r = fit_circle(test::add_noise(exact, sigma, rng), opt);
    ASSERT_EQ(r.covariance_source, CovarianceSource::kPointStd);
    errors.add(test::params(r) - test::params(truth));
    reported_sum += r.covariance;
  }
  const Eigen::Matrix3d reported = reported_sum / trials;
  const Eigen::Matrix3d kcr = circle_kcr_bound(exact, truth, sigma);
  for (int k = 0; k < 3; ++k) {
    // A given point std makes the covariance sigma^2 (J^T J)^-1, the bound
    // itself up to the Jacobian's dependence on the noisy estimate; the
    // scatter's variances have a sampling std of sqrt(2 / 500) = 6.3%.
    EXPECT_NEAR(reported(k, k) / kcr(k, k), 1.0, 0.02) << "parameter " << k;
    EXPECT_NEAR(reported(k, k) / errors.mse()(k, k), 1.0, 0.20) << "parameter " << k;
  }
}

TEST(CircleFitMonteCarlo, KasaIsBiasedOnSixtyDegreeArcHyperAndGeometricAreNot) {
  // 60 deg arc, 50 points, sigma / R = 1%. Kasa's excess grows with m and sigma (its bias does
  // not shrink with m); here it is ~2.8x the bound, Hyper and geometric ~0.99x.
  const Circle truth{Eigen::Vector2d(0.45, -0.12), 0.0125};
  const double sigma = 0.01 * truth.radius;
  const auto exact = test::arc_points(truth, 60.0, 50);
  const Eigen::Matrix3d kcr = circle_kcr_bound(exact, truth, sigma);

  std::mt19937_64 rng(4242);
  ErrorMoments kasa, hyper, geometric;
  for (int t = 0; t < 1000; ++t) {
    const auto pts = test::add_noise(exact, sigma, rng);
    kasa.add(test::params(fit_circle_kasa(pts)) - test::params(truth));
    hyper.add(test::params(fit_circle_hyper(pts)) - test::params(truth));
    geometric.add(test::params(fit_circle(pts)) - test::params(truth));
  }
  const double bound = kcr.trace();
  EXPECT_GT(kasa.mse().trace() / bound, 2.0);
  EXPECT_NEAR(hyper.mse().trace() / bound, 1.0, 0.10);
  EXPECT_NEAR(geometric.mse().trace() / bound, 1.0, 0.10);
  // The bias is towards small circles: Kasa's mean radius error is many of its own standard
  // errors below zero.
  const double kasa_se = std::sqrt(kasa.mse()(2, 2) / kasa.n);
  EXPECT_LT(kasa.mean()(2), -5.0 * kasa_se);
  const double hyper_se = std::sqrt(hyper.mse()(2, 2) / hyper.n);
  EXPECT_LT(std::abs(hyper.mean()(2)), 3.0 * hyper_se);
}

}  // namespace
}  // namespace contactid
