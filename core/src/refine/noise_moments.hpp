// The mean and covariance that pose noise gives a function of the pose, to
// second order: r(u) ~ r0 + G u + 1/2 u^T H u for u ~ N(0, I) the noise in
// stds along the columns of its covariance factor. The mean moves by
// 1/2 tr H, and the covariance is G G^T + 1/2 sum_kl H_kl H_kl^T. The
// second-order part is not small beside the first where two residuals are
// nearly parallel: c23's rim and wall rows near upright, where orientation
// noise moves both alike to first order and their difference is left to
// the curvature (at 2 deg with 5 um of position noise and 0.05 deg of
// orientation noise it was 12 times the first-order variance of that
// direction), and a contact point running along a closely conforming rim.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>

namespace contactid::refinement {

struct NoiseMoments {
  Eigen::MatrixXd first_order;   ///< G G^T
  Eigen::MatrixXd second_order;  ///< 1/2 sum_kl H_kl H_kl^T
  Eigen::VectorXd shift;         ///< 1/2 tr H
};

/// Steps along the noise's axes, in noise stds: small against the scale on
/// which the rows and conditions bend, large enough that second differences
/// of values ~0.3 m keep rounding near 1e-14 m.
inline constexpr double kNoiseMomentStep = 0.1;

/// r(u) into `out` (resized by the callee); false where r is undefined.
using NoisyFunction =
    std::function<bool(const Eigen::Matrix<double, 6, 1>& u, Eigen::VectorXd& out)>;

/// The moments of `r` by central differences of step `step` (noise stds)
/// along the axes k with moves[k] (the others are noiseless): two
/// evaluations per axis and two per pair of axes, one at u = 0. False where r
/// is undefined at a step or changes its size.
bool noise_moments(const NoisyFunction& r, const std::array<bool, 6>& moves, double step,
                   NoiseMoments& out);

}  // namespace contactid::refinement
