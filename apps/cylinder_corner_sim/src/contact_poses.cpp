// The exact contact poses of the corner and edge phases (cylinder_sim.hpp).
#include <Eigen/Geometry>
#include <cmath>

#include "contactid/cylsim/cylinder_sim.hpp"

namespace contactid::cylsim {
namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// A right-handed frame whose z axis is `axis`, spun about it by `spin` so
// that the contact point has both u and v non-zero in G.
Eigen::Matrix3d frame_with_z(const Eigen::Vector3d& axis, double spin) {
  const Eigen::Vector3d z = axis.normalized();
  const Eigen::Vector3d helper =
      std::abs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x = helper.cross(z).normalized();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  return R * about(Eigen::Vector3d::UnitZ(), spin);
}

// The corner phase's base orientation: the axis leaves the corner outwards
// and downwards (over the box it rises, so only the corner is touched).
Eigen::Matrix3d corner_base() { return frame_with_z(Eigen::Vector3d(1.0, 1.0, -1.0), 0.5); }

// The edge phase's base orientation: the axis across the edge, along W y.
Eigen::Matrix3d edge_base() { return frame_with_z(Eigen::Vector3d::UnitY(), -0.7); }

double wave(double amplitude, double cycles, double phase, double s, double duration) {
  return amplitude * std::sin(kTwoPi * cycles * s / duration + phase);
}

}  // namespace

Pose corner_pose(const CylinderSimConfig& c, double s) {
  const double T = c.corner_duration;
  const Eigen::Matrix3d Rc = corner_base();
  // Contact on the axis's lowest generator: the direction from the corner to
  // the axis is the up direction made normal to the axis.
  const Eigen::Vector3d a = Rc.col(2);
  const Eigen::Vector3d up = (Eigen::Vector3d::UnitZ() - a.z() * a).normalized();
  const Eigen::Vector3d uv = -c.cylinder_radius * (Rc.transpose() * up);  // (u, v, 0) in G
  const Eigen::Matrix3d R =
      about(Eigen::Vector3d::UnitX(), wave(c.pivot_amplitude, 1.0, 0.0, s, T)) *
      about(Eigen::Vector3d::UnitY(), wave(c.pivot_amplitude, 1.5, 0.6, s, T)) * Rc;
  const double w = c.grasp_offset + wave(c.axial_slide, 1.0, 0.3, s, T);
  const Eigen::Vector3d q_g(uv.x(), uv.y(), w);
  return Pose{R, c.corner - R * q_g};
}

Pose edge_pose(const CylinderSimConfig& c, double s) {
  const double T = c.edge_duration;
  const Eigen::Matrix3d Re = edge_base();
  // Rx(alpha) Rz(beta) Re keeps R^T d = Re^T e_z, d = Rx(alpha) e_z the
  // common normal: the contact stays on one generator, r d below the axis.
  const double alpha = -c.edge_tilt + wave(c.edge_rock_amplitude, 1.0, 0.0, s, T);
  const double beta = wave(c.edge_swing_amplitude, 1.0, 1.1, s, T);
  const Eigen::Matrix3d R =
      about(Eigen::Vector3d::UnitX(), alpha) * about(Eigen::Vector3d::UnitZ(), beta) * Re;
  const Eigen::Vector3d contact_g =
      -c.cylinder_radius * (Re.transpose() * Eigen::Vector3d::UnitZ()) +
      (c.grasp_offset + wave(c.axial_slide, 1.0, 0.8, s, T)) * Eigen::Vector3d::UnitZ();
  // Along the edge, from a point 10 cm inside the corner.
  const Eigen::Vector3d contact_w(c.corner.x() - 0.1 + wave(c.edge_slide, 1.0, 0.2, s, T),
                                  c.corner.y(), c.corner.z());
  return Pose{R, contact_w - R * contact_g};
}

}  // namespace contactid::cylsim
