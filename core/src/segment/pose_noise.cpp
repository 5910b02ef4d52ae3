#include "contactid/segment/pose_noise.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace contactid {
namespace {

constexpr int kHalfSpan = 4;  // neighbours on each side
constexpr int kDegree = 3;    // cubic: smooth motion, nothing of the noise

// Weights w with prediction(0) = sum_k w_k f(t_k) for the least-squares
// polynomial through the neighbours, and 1 + |w|^2, the variance factor of
// f(0) - prediction for unit noise.
struct Predictor {
  Eigen::VectorXd weights;
  double variance_factor = 1.0;
};

Predictor leave_one_out_predictor(const std::vector<PoseMatrix>& poses, std::size_t centre) {
  const double t0 = poses[centre].t;
  const double span = poses[centre + kHalfSpan].t - poses[centre - kHalfSpan].t;
  Eigen::MatrixXd X(2 * kHalfSpan, kDegree + 1);
  int row = 0;
  for (int k = -kHalfSpan; k <= kHalfSpan; ++k) {
    if (k == 0) continue;
    // Scaled time keeps the Vandermonde matrix well conditioned at any rate.
    const double u = (poses[centre + k].t - t0) / span;
    for (int d = 0; d <= kDegree; ++d) X(row, d) = std::pow(u, d);
    ++row;
  }
  // prediction(0) = e_0^T (X^T X)^-1 X^T f
  const Eigen::MatrixXd pinv = X.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(row, row));
  Predictor p;
  p.weights = pinv.row(0).transpose();
  p.variance_factor = 1.0 + p.weights.squaredNorm();
  return p;
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

double robust_std(std::vector<double>& scaled_abs_errors) {
  if (scaled_abs_errors.empty()) return 0.0;
  auto mid = scaled_abs_errors.begin() + static_cast<std::ptrdiff_t>(scaled_abs_errors.size() / 2);
  std::nth_element(scaled_abs_errors.begin(), mid, scaled_abs_errors.end());
  return 1.4826 * *mid;
}

}  // namespace

PoseNoise estimate_pose_noise(std::span<const std::vector<PoseMatrix>> inputs) {
  std::vector<double> position_errors, orientation_errors;
  PoseNoise noise;
  for (const auto& poses : inputs) {
    if (poses.size() < 2 * kHalfSpan + 1) continue;
    for (std::size_t c = kHalfSpan; c + kHalfSpan < poses.size(); ++c) {
      const Predictor pred = leave_one_out_predictor(poses, c);
      const double scale = 1.0 / std::sqrt(pred.variance_factor);
      const Eigen::Matrix3d Rc_t = poses[c].R().transpose();
      Eigen::Vector3d p_hat = Eigen::Vector3d::Zero(), w_hat = Eigen::Vector3d::Zero();
      int j = 0;
      for (int k = -kHalfSpan; k <= kHalfSpan; ++k) {
        if (k == 0) continue;
        const auto& s = poses[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) + k)];
        p_hat += pred.weights(j) * s.p();
        w_hat += pred.weights(j) * rotation_vector(Rc_t * s.R());
        ++j;
      }
      // The sample's own rotation vector relative to itself is zero.
      const Eigen::Vector3d ep = poses[c].p() - p_hat;
      for (int a = 0; a < 3; ++a) {
        position_errors.push_back(std::abs(ep(a)) * scale);
        orientation_errors.push_back(std::abs(w_hat(a)) * scale);
      }
      ++noise.samples;
    }
  }
  noise.position_std = robust_std(position_errors);
  noise.orientation_std = robust_std(orientation_errors);
  return noise;
}

}  // namespace contactid
