// Geometric (orthogonal-distance) circle fit with Ceres, and its covariance.
#include <ceres/ceres.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "circle_fit_internal.hpp"
#include "contactid/errors.hpp"
#include "contactid/fit/circle_fit.hpp"

namespace contactid {

namespace {

const std::string kWho = "geometric circle fit";

// r = w (|u - c| - R) for one normalised point u, parameters (cx, cy, R).
class OrthogonalResidual final : public ceres::SizedCostFunction<1, 3> {
 public:
  OrthogonalResidual(Eigen::Vector2d u, double weight) : u_(std::move(u)), weight_(weight) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* q = parameters[0];
    const Eigen::Vector2d d(u_.x() - q[0], u_.y() - q[1]);
    const double rho = d.norm();
    residuals[0] = weight_ * (rho - q[2]);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      // At the centre the distance has no gradient; zero is a valid subgradient.
      const Eigen::Vector2d dir = rho > 0.0 ? Eigen::Vector2d(d / rho) : Eigen::Vector2d::Zero();
      jacobians[0][0] = -weight_ * dir.x();
      jacobians[0][1] = -weight_ * dir.y();
      jacobians[0][2] = -weight_;
    }
    return true;
  }

 private:
  Eigen::Vector2d u_;
  double weight_;
};

struct Seed {
  Circle circle;
  std::string method;
};

// Hyper first (no essential bias, so the fewest iterations); Taubin and Pratt only when Hyper
// yields no circle.
Seed algebraic_seed(const fit_detail::NormalizedPoints& p) {
  using Fit = Circle (*)(const fit_detail::NormalizedPoints&);
  const std::pair<Fit, const char*> chain[] = {{fit_detail::hyper_normalized, "hyper"},
                                               {fit_detail::taubin_normalized, "taubin"},
                                               {fit_detail::pratt_normalized, "pratt"}};
  std::string failures;
  for (const auto& [fit, name] : chain) {
    try {
      return Seed{fit(p), name};
    } catch (const NotIdentifiable& e) {
      failures += std::string(failures.empty() ? "" : "; ") + e.what();
    }
  }
  throw NotIdentifiable(kWho + ": no algebraic seed: " + failures);
}

}  // namespace

CircleFitResult fit_circle(std::span<const Eigen::Vector2d> points,
                           const CircleFitOptions& options) {
  if (options.point_std && !(*options.point_std > 0.0 && std::isfinite(*options.point_std))) {
    throw std::invalid_argument(kWho + ": point_std must be positive and finite, got " +
                                fit_detail::format_number(*options.point_std));
  }
  const fit_detail::NormalizedPoints p = fit_detail::normalize_points(points, kWho);
  const Seed seed = algebraic_seed(p);
  const std::size_t m = p.size();
  // Whitening in normalised units: a point std sigma becomes sigma / scale.
  const double weight = options.point_std ? p.scale / *options.point_std : 1.0;

  double q[3] = {seed.circle.center.x(), seed.circle.center.y(), seed.circle.radius};
  ceres::Problem problem;
  for (Eigen::Index i = 0; i < p.u.rows(); ++i) {
    problem.AddResidualBlock(new OrthogonalResidual(p.u.row(i).transpose(), weight), nullptr, q);
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = 100;
  solver_options.function_tolerance = 1e-15;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.logging_type = ceres::SILENT;
  solver_options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);

  const Circle fitted{Eigen::Vector2d(q[0], q[1]), q[2]};
  const double cond = fit_detail::direction_condition_number(p.u, fitted);
  if (summary.termination_type != ceres::CONVERGENCE || !(fitted.radius > 0.0)) {
    throw NotIdentifiable(kWho + ": Ceres did not converge to a circle (" + summary.message +
                          "; radius " + fit_detail::format_number(fitted.radius) +
                          ", condition number " + fit_detail::format_number(cond) + ")");
  }
  fit_detail::require_condition(cond, options.max_condition_number, kWho);

  double ssr = 0.0;  // normalised units, unweighted
  for (Eigen::Index i = 0; i < p.u.rows(); ++i) {
    const double r = (p.u.row(i).transpose() - fitted.center).norm() - fitted.radius;
    ssr += r * r;
  }

  CircleFitResult result;
  const Circle original = p.to_original(fitted);
  result.center = original.center;
  result.radius = original.radius;
  result.rms = p.scale * std::sqrt(ssr / static_cast<double>(m));
  result.point_count = m;
  result.condition_number = cond;
  result.seed_method = seed.method;

  if (!options.point_std && m == 3) {
    result.covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
    result.covariance_source = CovarianceSource::kNone;
    return result;
  }

  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  // Consistent with max_condition_number: J^T J squares the condition number.
  cov_options.min_reciprocal_condition_number =
      1.0 / (options.max_condition_number * options.max_condition_number);
  cov_options.num_threads = 1;
  ceres::Covariance covariance(cov_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{q, q}};
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> cov;
  if (!covariance.Compute(blocks, &problem) || !covariance.GetCovarianceBlock(q, q, cov.data())) {
    throw NotIdentifiable(kWho + ": ceres::Covariance failed (condition number " +
                          fit_detail::format_number(cond) + ")");
  }
  // (J^T J)^-1 is the covariance only for whitened residuals; otherwise scale by the residual
  // variance. Then map normalised units back: (cx, cy, R) = centroid + scale * (...).
  const double s2 = options.point_std ? 1.0 : ssr / static_cast<double>(m - 3);
  result.covariance = p.scale * p.scale * s2 * Eigen::Matrix3d(cov);
  result.covariance_source =
      options.point_std ? CovarianceSource::kPointStd : CovarianceSource::kResiduals;
  return result;
}

}  // namespace contactid
