#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "contactid/sim/profiles.hpp"
#include "contactid/sim/timeline.hpp"

namespace contactid::sim {
namespace {

// A body-frame axis orthogonal to the rotation from `from` to `to`, so the
// wobble is not just a change of slerp speed.
Eigen::Vector3d wobble_axis(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to) {
  const Eigen::AngleAxisd rel(from.transpose() * to);
  const Eigen::Vector3d axis = rel.angle() > 1e-9 ? rel.axis() : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d w = axis.cross(Eigen::Vector3d::UnitX());
  if (w.norm() < 0.3) w = axis.cross(Eigen::Vector3d::UnitY());
  return w.normalized();
}

}  // namespace

Pose FreeMotion::at(double tau) const {
  const double x = std::clamp(tau / duration, 0.0, 1.0);
  const double s = min_jerk(x);
  const double b = bump(x);
  const double rise = std::max(from.p.z(), to.p.z()) + lift - 0.5 * (from.p.z() + to.p.z());
  Pose out;
  out.p = from.p + s * (to.p - from.p) + b * rise * Eigen::Vector3d::UnitZ();
  const Eigen::Quaterniond q0(from.R);
  const Eigen::Quaterniond q1(to.R);
  out.R = q0.slerp(s, q1).toRotationMatrix() *
          Eigen::AngleAxisd(b * wobble, wobble_axis(from.R, to.R)).toRotationMatrix();
  if (x == 0.0) out = from;  // exact ends: no quaternion round trip
  if (x == 1.0) out = to;
  return out;
}

}  // namespace contactid::sim
