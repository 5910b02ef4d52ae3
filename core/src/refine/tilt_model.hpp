// The relaxed assumptions of the refinement (the paper's assumptions 3 and 4):
// the held object's frame is not G but G turned by R_g = exp([gx, gy, 0]^),
// and the environment is not W's axes but W turned by R_e = exp([ex, ey, 0]^)
// about a pivot c. A contact model written for the rigid assumptions then
// holds for the pose
//
//     R' = R_e^T R R_g,   p' = c + R_e^T (p - c),
//
// so every plugin gets the tilts without knowing of them: the refinement
// evaluates its rows at the tilted pose, and their derivatives by the angles
// by central differences. Rotations about the object's own axis and about
// the environment's vertical are left out (a round peg and a round hole do
// not see them).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "contactid/pose.hpp"

namespace contactid::refinement {

/// The four angles in the order grasp x, grasp y, environment x, environment y.
inline constexpr std::size_t kTiltAngles = 4;
inline const std::array<std::string, kTiltAngles> kTiltNames = {
    "grasp_tilt_x", "grasp_tilt_y", "environment_tilt_x", "environment_tilt_y"};

struct TiltModel {
  std::array<double, kTiltAngles> angles{};  ///< radians
  std::array<bool, kTiltAngles> free{};      ///< refined (else held at `angles`)
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();

  bool any_free() const { return free[0] || free[1] || free[2] || free[3]; }
};

/// exp([x, y, 0]^).
Eigen::Matrix3d tilt_rotation(double x, double y);

/// The pose the rigid contact models see: (R_e^T R R_g, c + R_e^T (p - c)).
PoseMatrix tilted_pose(const PoseMatrix& pose, const std::array<double, kTiltAngles>& angles,
                       const Eigen::Vector3d& pivot);

/// The pose noise's covariance (position, world-frame rotation vector) in the
/// tilted environment's axes: both halves turned by R_e^T. R_g, applied on
/// the right, leaves world-frame rotation noise as it is.
Eigen::Matrix<double, 6, 6> tilted_covariance(const Eigen::Matrix<double, 6, 6>& covariance,
                                              const std::array<double, kTiltAngles>& angles);

}  // namespace contactid::refinement
