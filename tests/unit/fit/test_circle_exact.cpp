// Exact points: every fit must return the circle they lie on, on full and partial arcs and far
// from the origin (which is what the centring in the algebraic fits is for).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "circle_samples.hpp"
#include "contactid/fit/circle_fit.hpp"

namespace contactid {
namespace {

using Method = Circle (*)(std::span<const Eigen::Vector2d>);

Circle geometric(std::span<const Eigen::Vector2d> pts) {
  const CircleFitResult r = fit_circle(pts);
  return Circle{r.center, r.radius};
}

struct NamedMethod {
  const char* name;
  Method fit;
};
const NamedMethod kMethods[] = {{"kasa", fit_circle_kasa},
                                {"pratt", fit_circle_pratt},
                                {"taubin", fit_circle_taubin},
                                {"hyper", fit_circle_hyper},
                                {"geometric", geometric}};

struct Scene {
  const char* name;
  Circle circle;
};
const Scene kScenes[] = {{"unit", {Eigen::Vector2d(0.3, -0.7), 1.0}},
                         {"hole_mm", {Eigen::Vector2d(0.45, -0.12), 0.0125}},
                         {"far", {Eigen::Vector2d(50.0, -20.0), 0.5}}};

class ExactArc : public ::testing::TestWithParam<std::tuple<int, double, int>> {};

TEST_P(ExactArc, RecoversCircleTo1e9) {
  const auto [scene_index, arc_deg, method_index] = GetParam();
  const Scene& scene = kScenes[scene_index];
  const auto pts = test::arc_points(scene.circle, arc_deg, 25);
  const Circle got = kMethods[method_index].fit(pts);
  EXPECT_NEAR(got.center.x(), scene.circle.center.x(), 1e-9);
  EXPECT_NEAR(got.center.y(), scene.circle.center.y(), 1e-9);
  EXPECT_NEAR(got.radius, scene.circle.radius, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, ExactArc,
                         ::testing::Combine(::testing::Values(0, 1, 2),
                                            ::testing::Values(30.0, 60.0, 90.0, 360.0),
                                            ::testing::Values(0, 1, 2, 3, 4)),
                         [](const ::testing::TestParamInfo<ExactArc::ParamType>& info) {
                           return std::string(kScenes[std::get<0>(info.param)].name) + "_" +
                                  std::to_string(static_cast<int>(std::get<1>(info.param))) +
                                  "deg_" + kMethods[std::get<2>(info.param)].name;
                         });

TEST(GeometricFit, ExactPointsReportZeroResidualAndSeed) {
  const Circle truth{Eigen::Vector2d(0.45, -0.12), 0.0125};
  const auto pts = test::arc_points(truth, 90.0, 20);
  const CircleFitResult r = fit_circle(pts);
  EXPECT_EQ(r.point_count, 20u);
  EXPECT_EQ(r.seed_method, "hyper");
  EXPECT_EQ(r.covariance_source, CovarianceSource::kResiduals);
  EXPECT_LT(r.rms, 1e-12);
  // s^2 = SSR / (m - 3) is zero for exact points, and so is the covariance it scales.
  EXPECT_LT(r.covariance.cwiseAbs().maxCoeff(), 1e-20);
  EXPECT_GT(r.condition_number, 10.0);  // a quarter arc is not a full circle ...
  EXPECT_LT(r.condition_number, 30.0);  // ... but far from collinear
}

TEST(GeometricFit, FullCircleConditionNumberIsSqrtTwo) {
  // W^T W = m diag(1/2, 1/2, 1) for evenly spread directions.
  const auto pts = test::arc_points({Eigen::Vector2d(1.0, 2.0), 3.0}, 360.0, 12);
  EXPECT_NEAR(fit_circle(pts).condition_number, std::sqrt(2.0), 1e-9);
}

TEST(GeometricFit, WithPointStdCovarianceIsKcrBoundAtTheFit) {
  // For exact points the fitted circle is the truth, so sigma^2 (J^T J)^-1 from
  // ceres::Covariance must equal the KCR bound computed independently.
  const Circle truth{Eigen::Vector2d(0.45, -0.12), 0.0125};
  const auto pts = test::arc_points(truth, 60.0, 15);
  const double sigma = 2e-5;
  CircleFitOptions opt;
  opt.point_std = sigma;
  const CircleFitResult r = fit_circle(pts, opt);
  EXPECT_EQ(r.covariance_source, CovarianceSource::kPointStd);
  const Eigen::Matrix3d kcr = circle_kcr_bound(pts, truth, sigma);
  EXPECT_LT((r.covariance - kcr).norm(), 1e-8 * kcr.norm()) << r.covariance << "\n\n" << kcr;
}

TEST(GeometricFit, ThreePointsGiveTheCircleButNoCovarianceWithoutPointStd) {
  const Circle truth{Eigen::Vector2d(-0.2, 0.1), 0.02};
  const auto pts = test::arc_points(truth, 120.0, 3);
  const CircleFitResult r = fit_circle(pts);
  EXPECT_NEAR(r.radius, truth.radius, 1e-12);
  EXPECT_NEAR((r.center - truth.center).norm(), 0.0, 1e-12);
  EXPECT_EQ(r.covariance_source, CovarianceSource::kNone);
  EXPECT_TRUE(r.covariance.array().isNaN().all());

  CircleFitOptions opt;
  opt.point_std = 1e-5;
  const CircleFitResult w = fit_circle(pts, opt);
  EXPECT_EQ(w.covariance_source, CovarianceSource::kPointStd);
  const Eigen::Matrix3d kcr = circle_kcr_bound(pts, truth, 1e-5);
  EXPECT_LT((w.covariance - kcr).norm(), 1e-8 * kcr.norm());
}

TEST(KcrBound, FullCircleHasClosedForm) {
  // Evenly spread directions: W^T W = m diag(1/2, 1/2, 1).
  const std::size_t m = 16;
  const Circle truth{Eigen::Vector2d(0.0, 0.0), 1.0};
  const Eigen::Matrix3d k = circle_kcr_bound(test::arc_points(truth, 360.0, m), truth, 0.1);
  const Eigen::Matrix3d expected =
      0.01 / static_cast<double>(m) * Eigen::Vector3d(2.0, 2.0, 1.0).asDiagonal();
  EXPECT_LT((k - expected).norm(), 1e-14);
}

}  // namespace
}  // namespace contactid
