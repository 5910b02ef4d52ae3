#include "neighbour_pose.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace contactid::refinement {
namespace {

constexpr std::size_t kPerSide = 4;
constexpr std::size_t kReach = 8;
constexpr std::size_t kMinNeighbours = 5;

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

PoseMatrix neighbour_pose(const std::vector<PoseMatrix>& poses, std::size_t centre) {
  std::vector<std::size_t> used;
  for (std::size_t d = 1, before = 0; d <= kReach && before < kPerSide && d <= centre; ++d)
    if (!poses[centre - d].excluded) {
      used.push_back(centre - d);
      ++before;
    }
  for (std::size_t d = 1, after = 0; d <= kReach && after < kPerSide && centre + d < poses.size();
       ++d)
    if (!poses[centre + d].excluded) {
      used.push_back(centre + d);
      ++after;
    }
  if (used.size() < kMinNeighbours) return poses[centre];

  // Times relative to the sample keep the Vandermonde columns of order 1.
  const double t0 = poses[centre].t;
  double span = 0.0;
  for (std::size_t j : used) span = std::max(span, std::abs(poses[j].t - t0));
  const auto n = static_cast<Eigen::Index>(used.size());
  Eigen::MatrixXd V(n, 4);
  Eigen::MatrixXd Y(n, 6);
  const Eigen::Matrix3d reference = poses[used.front()].R();
  for (Eigen::Index k = 0; k < n; ++k) {
    const PoseMatrix& p = poses[used[static_cast<std::size_t>(k)]];
    const double x = (p.t - t0) / span;
    V.row(k) << 1.0, x, x * x, x * x * x;
    Y.block<1, 3>(k, 0) = p.p().transpose();
    Y.block<1, 3>(k, 3) = rotation_vector(reference.transpose() * p.R()).transpose();
  }
  // At x = 0 the cubic's value is its constant coefficient.
  const Eigen::RowVectorXd at_centre = V.colPivHouseholderQr().solve(Y).row(0);
  PoseMatrix out = poses[centre];
  for (int a = 0; a < 3; ++a) out.position[static_cast<std::size_t>(a)] = at_centre(a);
  const Eigen::Vector3d w = at_centre.tail<3>().transpose();
  const double angle = w.norm();
  const Eigen::Matrix3d R =
      angle > 0.0
          ? Eigen::Matrix3d(reference * Eigen::AngleAxisd(angle, w / angle).toRotationMatrix())
          : reference;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.rotation.data()) = R;
  return out;
}

}  // namespace contactid::refinement
