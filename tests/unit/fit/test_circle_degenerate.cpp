// Degenerate input must throw NotIdentifiable with a message that says why.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "circle_samples.hpp"
#include "contactid/errors.hpp"
#include "contactid/fit/circle_fit.hpp"

namespace contactid {
namespace {

using Points = std::vector<Eigen::Vector2d>;

// Runs every fit on pts and checks that each throws NotIdentifiable containing all of `parts`.
void expect_all_refuse(const Points& pts, const std::vector<std::string>& parts) {
  const std::vector<std::pair<std::string, std::function<void()>>> fits = {
      {"kasa", [&] { fit_circle_kasa(pts); }},
      {"pratt", [&] { fit_circle_pratt(pts); }},
      {"taubin", [&] { fit_circle_taubin(pts); }},
      {"hyper", [&] { fit_circle_hyper(pts); }},
      {"geometric", [&] { fit_circle(pts); }}};
  for (const auto& [name, fit] : fits) {
    try {
      fit();
      ADD_FAILURE() << name << " accepted degenerate input";
    } catch (const NotIdentifiable& e) {
      for (const auto& part : parts) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << name << ": '" << e.what() << "' lacks '" << part << "'";
      }
    }
  }
}

TEST(CircleFitDegenerate, FewerThanThreePoints) {
  expect_all_refuse({}, {"at least 3 points, got 0"});
  expect_all_refuse({{0.0, 0.0}, {1.0, 0.0}}, {"at least 3 points, got 2"});
}

TEST(CircleFitDegenerate, NonFinitePoint) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_all_refuse({{0.0, 0.0}, {1.0, nan}, {0.0, 1.0}, {1.0, 1.0}}, {"point 1 is not finite"});
  const double inf = std::numeric_limits<double>::infinity();
  expect_all_refuse({{0.0, 0.0}, {1.0, 0.0}, {inf, 1.0}}, {"point 2 is not finite"});
}

TEST(CircleFitDegenerate, CoincidentPoints) {
  expect_all_refuse(Points(5, Eigen::Vector2d(0.4, -0.1)), {"coincide"});
  expect_all_refuse(Points(4, Eigen::Vector2d::Zero()), {"coincide"});
}

TEST(CircleFitDegenerate, CollinearPoints) {
  Points line;
  for (int i = 0; i < 10; ++i) line.emplace_back(0.3 + 0.01 * i, -0.2 + 0.02 * i);
  expect_all_refuse(line, {"collinear", "condition number"});
  expect_all_refuse({{0.0, 0.0}, {1.0, 1.0}, {2.0, 2.0}}, {"collinear", "condition number"});
}

TEST(CircleFitDegenerate, NearlyCollinearPointsExceedTheConditionLimit) {
  // A 1e-5 rad arc of a 1 km circle: the points bend by 1e-8 of their length, well above
  // rounding, but the circle is not determined by anything real data could hold.
  const auto pts = test::arc_points({Eigen::Vector2d(0.0, -1e3), 1e3},
                                    1e-5 * 180.0 / std::numbers::pi, 20, 90.0);
  expect_all_refuse(pts, {"condition number", "exceeds the limit", "nearly collinear"});
}

TEST(CircleFitDegenerate, ConditionLimitIsAnOption) {
  const auto pts = test::arc_points({Eigen::Vector2d(0.0, 0.0), 1.0}, 30.0, 20);
  EXPECT_NO_THROW(fit_circle(pts));
  CircleFitOptions strict;
  strict.max_condition_number = 50.0;  // a 30 deg arc has ~175
  try {
    fit_circle(pts, strict);
    ADD_FAILURE() << "accepted";
  } catch (const NotIdentifiable& e) {
    EXPECT_NE(std::string(e.what()).find("condition number 17"), std::string::npos) << e.what();
  }
}

TEST(CircleFitDegenerate, BadPointStdIsAProgrammingError) {
  const auto pts = test::arc_points({Eigen::Vector2d(0.0, 0.0), 1.0}, 90.0, 10);
  CircleFitOptions opt;
  opt.point_std = 0.0;
  EXPECT_THROW(fit_circle(pts, opt), std::invalid_argument);
  opt.point_std = -1.0;
  EXPECT_THROW(fit_circle(pts, opt), std::invalid_argument);
}

TEST(KcrBoundDegenerate, RefusesWhatItCannotBound) {
  const Circle c{Eigen::Vector2d(0.0, 0.0), 1.0};
  const auto pts = test::arc_points(c, 90.0, 10);
  EXPECT_THROW(circle_kcr_bound(std::span(pts).first(2), c, 0.1), NotIdentifiable);
  EXPECT_THROW(circle_kcr_bound(pts, c, -0.1), std::invalid_argument);
  // Three points in only two directions (two coincide) leave W^T W singular.
  const Points two_dirs = {pts[0], pts[0], pts[5]};
  try {
    circle_kcr_bound(two_dirs, c, 0.1);
    ADD_FAILURE() << "accepted";
  } catch (const NotIdentifiable& e) {
    EXPECT_NE(std::string(e.what()).find("condition number"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace contactid
