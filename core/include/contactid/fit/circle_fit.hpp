// Circle fitting through 2-D points (the rim points of a hole).
//
// Points x_i, i = 1..m; circle (c, R), c = (cx, cy).
//
// Algebraic fits. Write the circle as A z + B x + C y + D = 0 with z = x^2 + y^2, a = (A, B, C,
// D), and the moment matrix M = Z^T Z / m of the rows Z_i = (z_i, x_i, y_i, 1). Each fit
// minimises a^T M a under a quadratic normalisation a^T N a = 1 (Gander, Golub & Strebel 1994;
// Al-Sharadqah & Chernov 2009):
//   Kasa    A = 1 (linear least squares on z + B x + C y + D); biased towards small circles on
//           partial arcs.
//   Pratt   N = P:  B^2 + C^2 - 4 A D = 1.
//   Taubin  N = T:  4 mean(z) A^2 + 4 mean(x) A B + 4 mean(y) A C + B^2 + C^2 = 1.
//   Hyper   N = 2 T - P; no essential bias (the part of the O(sigma^2) bias that does not
//           shrink as m grows vanishes), so on partial arcs it stays at the KCR bound where
//           Kasa does not.
// Pratt, Taubin and Hyper take the eigenvector of M a = eta N a with the smallest non-negative
// eta, computed through the SVD of Z (never forming M), after centring the points on their
// centroid and scaling them to unit rms distance, so that the result is invariant to
// translation and scale and the conditioning does not depend on where the hole is.
//
// Geometric fit (fit_circle). Minimises sum_i (r_i / s_i)^2, r_i = |x_i - c| - R (orthogonal
// distances), with Ceres (DENSE_QR, tight tolerances), seeded by Hyper (Taubin, then Pratt, if
// Hyper fails). With J the Jacobian of the r_i at the solution (rows -(cos phi_i, sin phi_i, 1),
// phi_i the direction of x_i seen from c):
//   covariance       = sigma^2 (J^T J)^-1, the first-order covariance of (cx, cy, R) for
//                      independent isotropic point noise of std sigma. sigma = point_std when
//                      given (residuals whitened, s_i = sigma); otherwise sigma^2 is estimated
//                      as SSR / (m - 3). It is the Kanatani-Cramer-Rao bound evaluated at the
//                      fitted circle. It is first order: bias and higher-order terms grow with
//                      (sigma / R) * condition_number and dominate on short, noisy arcs (60 deg,
//                      20 points, sigma = 5% of R: the actual MSE is ~3.6x this).
//   rms              = sqrt(SSR / m) of the unweighted orthogonal residuals, in point units.
//   condition_number = sigma_max / sigma_min of J: scale-, rotation- and translation-free; it
//                      grows as the arc shrinks (roughly like 1 / angle^2) and is infinite for
//                      collinear points. The covariance is ~ sigma^2 cond^2 / m in the worst
//                      direction.
// Exactly 3 points: the circle is determined but SSR / (m - 3) is not. With point_std the
// covariance is returned as above (covariance_source = kPointStd); without it the covariance is
// all NaN and covariance_source = kNone. The circle itself is still returned because it is
// exact; callers that need a covariance must give point_std or more points.
//
// Failure: fewer than 3 points, a non-finite coordinate, coincident points, (nearly) collinear
// points, a condition number above CircleFitOptions::max_condition_number, or a Ceres failure
// throw contactid::NotIdentifiable whose message says which and quotes the condition number
// where one applies. No function returns a circle the data cannot support.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>

namespace contactid {

struct Circle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

enum class CovarianceSource {
  kPointStd,   ///< from the given point_std (whitened residuals)
  kResiduals,  ///< scaled by s^2 = SSR / (m - 3)
  kNone,       ///< not determined (3 points, no point_std): covariance is all NaN
};

struct CircleFitResult {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (cx, cy, R)
  double rms = 0.0;  ///< of the orthogonal residuals |x_i - c| - R, in point units
  std::size_t point_count = 0;
  double condition_number = 0.0;  ///< of the orthogonal-residual Jacobian at the solution
  std::string seed_method;        ///< "hyper", "taubin" or "pratt"
  CovarianceSource covariance_source = CovarianceSource::kNone;
};

/// Algebraic fits (see the file comment). Throw NotIdentifiable on degenerate input.
Circle fit_circle_kasa(std::span<const Eigen::Vector2d> points);
Circle fit_circle_pratt(std::span<const Eigen::Vector2d> points);
Circle fit_circle_taubin(std::span<const Eigen::Vector2d> points);
Circle fit_circle_hyper(std::span<const Eigen::Vector2d> points);

struct CircleFitOptions {
  /// Known isotropic std of every point (same units as the points), > 0.
  std::optional<double> point_std;
  /// Refuse fits whose condition number exceeds this. At 1e8 the normal equations would have
  /// lost every digit (cond^2 * eps ~ 1), so nothing beyond it is supported by the data.
  double max_condition_number = 1e8;
};

/// Geometric (orthogonal-distance) fit with its covariance (see the file comment).
CircleFitResult fit_circle(std::span<const Eigen::Vector2d> points,
                           const CircleFitOptions& options = {});

/// Kanatani-Cramer-Rao bound on the covariance of (cx, cy, R) for unbiased estimators under
/// isotropic Gaussian point noise of std sigma: sigma^2 (W^T W)^-1 with rows
/// W_i = (cos phi_i, sin phi_i, 1), phi_i the direction of true point i seen from the true
/// centre. Throws NotIdentifiable when W^T W is singular (fewer than 3 distinct directions),
/// std::invalid_argument when sigma is negative or not finite.
Eigen::Matrix3d circle_kcr_bound(std::span<const Eigen::Vector2d> true_points, const Circle& truth,
                                 double sigma);

}  // namespace contactid
