#include "tilt_model.hpp"

#include <Eigen/Geometry>

namespace contactid::refinement {

Eigen::Matrix3d tilt_rotation(double x, double y) {
  const Eigen::Vector3d v(x, y, 0.0);
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

PoseMatrix tilted_pose(const PoseMatrix& pose, const std::array<double, kTiltAngles>& angles,
                       const Eigen::Vector3d& pivot) {
  // The rigid model's poses stay the measured ones to the bit (c + (p - c)
  // need not be p).
  if (angles == std::array<double, kTiltAngles>{}) return pose;
  const Eigen::Matrix3d Rg = tilt_rotation(angles[0], angles[1]);
  const Eigen::Matrix3d Re = tilt_rotation(angles[2], angles[3]);
  const Eigen::Matrix3d R = Re.transpose() * pose.R() * Rg;
  const Eigen::Vector3d p = pivot + Re.transpose() * (pose.p() - pivot);
  PoseMatrix out = pose;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.rotation.data()) = R;
  Eigen::Map<Eigen::Vector3d>(out.position.data()) = p;
  return out;
}

Eigen::Matrix<double, 6, 6> tilted_covariance(const Eigen::Matrix<double, 6, 6>& covariance,
                                              const std::array<double, kTiltAngles>& angles) {
  if (angles[2] == 0.0 && angles[3] == 0.0) return covariance;
  Eigen::Matrix<double, 6, 6> T = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d Re = tilt_rotation(angles[2], angles[3]);
  T.topLeftCorner<3, 3>() = Re.transpose();
  T.bottomRightCorner<3, 3>() = Re.transpose();
  return T * covariance * T.transpose();
}

}  // namespace contactid::refinement
