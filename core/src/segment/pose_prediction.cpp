#include "pose_prediction.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace contactid::segment_detail {
namespace {

constexpr std::size_t kHalfSpan = 4;  // neighbours on each side
constexpr std::size_t kReach = 12;    // furthest neighbour, in samples
constexpr std::size_t kOneSided = 6;  // neighbours of a one-sided prediction
constexpr int kDegree = 3;            // cubic: smooth motion, nothing of the noise

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Up to `wanted` usable samples walking from `centre` in direction `step`.
std::vector<std::size_t> walk(const std::vector<PoseMatrix>& poses, std::size_t centre,
                              std::ptrdiff_t step, std::size_t wanted) {
  std::vector<std::size_t> out;
  for (std::size_t d = 1; d <= kReach && out.size() < wanted; ++d) {
    const std::ptrdiff_t j =
        static_cast<std::ptrdiff_t>(centre) + step * static_cast<std::ptrdiff_t>(d);
    if (j < 0 || j >= static_cast<std::ptrdiff_t>(poses.size())) break;
    if (!poses[static_cast<std::size_t>(j)].excluded) out.push_back(static_cast<std::size_t>(j));
  }
  return out;
}

}  // namespace

std::optional<PredictionError> prediction_error(const std::vector<PoseMatrix>& poses,
                                                std::size_t centre, Neighbours neighbours) {
  std::vector<std::size_t> used;
  int degree = kDegree;
  if (neighbours == Neighbours::before || neighbours == Neighbours::after) {
    // Extrapolating a cubic through its own 4 points amplifies the noise 8x;
    // a quadratic fitted to 6 keeps the prediction's noise near a pose's.
    used = walk(poses, centre, neighbours == Neighbours::before ? -1 : +1, kOneSided);
    if (used.size() < kOneSided) return std::nullopt;
    degree = kDegree - 1;
  } else {
    std::vector<std::size_t> before = walk(poses, centre, -1, 2 * kHalfSpan);
    std::vector<std::size_t> after = walk(poses, centre, +1, 2 * kHalfSpan);
    std::size_t nb = std::min(before.size(), kHalfSpan), na = std::min(after.size(), kHalfSpan);
    if (neighbours == Neighbours::symmetric) {
      if (nb < kHalfSpan || na < kHalfSpan) return std::nullopt;
    } else {
      nb = std::min(before.size(), 2 * kHalfSpan - na);
      na = std::min(after.size(), 2 * kHalfSpan - nb);
      if (nb + na < 2 * kHalfSpan) return std::nullopt;
    }
    used.assign(before.begin(), before.begin() + static_cast<std::ptrdiff_t>(nb));
    used.insert(used.end(), after.begin(), after.begin() + static_cast<std::ptrdiff_t>(na));
  }

  const double t0 = poses[centre].t;
  double span = 0.0;
  for (std::size_t j : used) span = std::max(span, std::abs(poses[j].t - t0));
  const auto n = static_cast<Eigen::Index>(used.size());
  Eigen::MatrixXd X(n, degree + 1);
  for (Eigen::Index r = 0; r < n; ++r) {
    // Scaled time keeps the Vandermonde matrix well conditioned at any rate.
    const double u = (poses[used[static_cast<std::size_t>(r)]].t - t0) / span;
    for (int d = 0; d <= degree; ++d) X(r, d) = std::pow(u, d);
  }
  // prediction(0) = e_0^T (X^T X)^-1 X^T f: one weight per neighbour.
  const Eigen::MatrixXd pinv = X.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::VectorXd w = pinv.row(0).transpose();
  // f(0) - prediction has variance (1 + |w|^2) sigma^2 for independent noise.
  const double scale = 1.0 / std::sqrt(1.0 + w.squaredNorm());

  const Eigen::Matrix3d Rc_t = poses[centre].R().transpose();
  Eigen::Vector3d p_hat = Eigen::Vector3d::Zero(), w_hat = Eigen::Vector3d::Zero();
  for (Eigen::Index r = 0; r < n; ++r) {
    const PoseMatrix& s = poses[used[static_cast<std::size_t>(r)]];
    p_hat += w(r) * s.p();
    w_hat += w(r) * rotation_vector(Rc_t * s.R());
  }
  // The sample's own rotation vector relative to itself is zero.
  return PredictionError{(poses[centre].p() - p_hat) * scale, -w_hat * scale};
}

}  // namespace contactid::segment_detail
