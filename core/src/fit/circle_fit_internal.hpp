// Shared machinery of the circle fits (private to core/src/fit). Every fit works on points
// centred on their centroid and scaled to unit rms distance, so that thresholds are
// dimensionless and the conditioning does not depend on where the circle is.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>

#include "contactid/fit/circle_fit.hpp"

namespace contactid::fit_detail {

/// Points mapped by u = (x - centroid) / scale; scale = rms distance from the centroid.
struct NormalizedPoints {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double scale = 1.0;
  Eigen::Matrix<double, Eigen::Dynamic, 2> u;

  std::size_t size() const { return static_cast<std::size_t>(u.rows()); }
  Circle to_original(const Circle& normalized) const {
    return Circle{centroid + scale * normalized.center, scale * normalized.radius};
  }
};

/// Validates and normalises. Throws NotIdentifiable for fewer than 3 points, a non-finite
/// coordinate, coincident points or points collinear to rounding. `who` prefixes messages.
NormalizedPoints normalize_points(std::span<const Eigen::Vector2d> points, const std::string& who);

/// sigma_max / sigma_min of the rows (cos phi_i, sin phi_i, 1), phi_i the direction of point i
/// seen from the centre; infinite when the matrix is rank deficient.
double direction_condition_number(const Eigen::Matrix<double, Eigen::Dynamic, 2>& u,
                                  const Circle& circle);

/// Throws NotIdentifiable when cond exceeds limit (points on too short an arc).
void require_condition(double cond, double limit, const std::string& who);

/// Algebraic fits on normalised points; the result is in normalised coordinates. They throw
/// NotIdentifiable when the coefficients describe no finite circle.
Circle kasa_normalized(const NormalizedPoints& points);
Circle pratt_normalized(const NormalizedPoints& points);
Circle taubin_normalized(const NormalizedPoints& points);
Circle hyper_normalized(const NormalizedPoints& points);

/// "3.2e+09"-style formatting for messages.
std::string format_number(double value);

}  // namespace contactid::fit_detail
