// Kanatani-Cramer-Rao bound for circle fitting under isotropic Gaussian point noise.
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>
#include <string>

#include "circle_fit_internal.hpp"
#include "contactid/errors.hpp"
#include "contactid/fit/circle_fit.hpp"

namespace contactid {

Eigen::Matrix3d circle_kcr_bound(std::span<const Eigen::Vector2d> true_points, const Circle& truth,
                                 double sigma) {
  const std::string who = "circle KCR bound";
  if (!(sigma >= 0.0 && std::isfinite(sigma))) {
    throw std::invalid_argument(who + ": sigma must be non-negative and finite, got " +
                                fit_detail::format_number(sigma));
  }
  if (true_points.size() < 3) {
    throw NotIdentifiable(who + ": needs at least 3 points, got " +
                          std::to_string(true_points.size()));
  }
  Eigen::Matrix<double, Eigen::Dynamic, 3> w(static_cast<Eigen::Index>(true_points.size()), 3);
  for (std::size_t i = 0; i < true_points.size(); ++i) {
    const Eigen::Vector2d d = true_points[i] - truth.center;
    const double rho = d.norm();
    if (!(rho > 0.0) || !std::isfinite(rho)) {
      throw NotIdentifiable(who + ": point " + std::to_string(i) +
                            " has no direction from the centre (distance " +
                            fit_detail::format_number(rho) + ")");
    }
    w.row(static_cast<Eigen::Index>(i)) << d.x() / rho, d.y() / rho, 1.0;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>> svd(w, Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  // Rounding in W limits the inverse to ~1/sqrt(eps) in condition.
  if (!(s(2) > 1e-8 * s(0))) {
    throw NotIdentifiable(who + ": the directions do not determine the circle (condition number " +
                          fit_detail::format_number(s(2) > 0.0 ? s(0) / s(2) : INFINITY) + ")");
  }
  const Eigen::Matrix3d v = svd.matrixV();
  return sigma * sigma * v * s.cwiseInverse().cwiseAbs2().asDiagonal() * v.transpose();
}

}  // namespace contactid
