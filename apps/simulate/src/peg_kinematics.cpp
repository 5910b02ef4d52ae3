#include "contactid/sim/peg_kinematics.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace contactid::sim {

Eigen::Matrix3d peg_orientation(double psi, double theta, double phi) {
  // Rx(pi) built exactly: AngleAxis(pi) would leave sin(pi) ~ 1e-16 terms.
  const Eigen::Matrix3d flip = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitY()))
             .toRotationMatrix() *
         flip * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Vector3d lowest_rim_direction(const Eigen::Matrix3d& R) {
  const double s = std::hypot(R(2, 0), R(2, 1));
  return Eigen::Vector3d(-R(2, 0) / s, -R(2, 1) / s, 0.0);
}

Eigen::Vector3d to_world(const Eigen::Matrix3d& R, const Eigen::Vector3d& p, double peg_length,
                         const Eigen::Vector3d& q_m) {
  return p + R * (q_m + peg_length * Eigen::Vector3d::UnitZ());
}

Eigen::Vector3d tool_position(const Eigen::Matrix3d& R, double peg_length,
                              const Eigen::Vector3d& q_m, const Eigen::Vector3d& target) {
  return target - R * (q_m + peg_length * Eigen::Vector3d::UnitZ());
}

double c23_axial_offset(double peg_radius, double hole_radius, double theta) {
  return (2.0 * peg_radius * std::cos(theta) - 2.0 * hole_radius) / std::sin(theta);
}

double max_c23_tilt(double peg_radius, double hole_radius) {
  return std::acos(peg_radius / hole_radius);
}

}  // namespace contactid::sim
