// Geometry shared by the cylinder-on-a-box contact models (the paper's
// Fig. 1: a cylindrical object pivoting on a corner).
//
// The tool frame G holds a cylinder of radius r with its axis along G's z
// axis through G's origin (the gripper centres it); a point of its side is
// r (cos f, sin f, 0) + w e_z in G. The environment is a box whose top corner
// is C = (corner_x, corner_y, corner_z) in W and whose top edge through C runs
// along W's x axis: the line (x, corner_y, corner_z).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cmath>

#include "contactid/plugin_sdk.hpp"

namespace contactid::cylinder {

inline const char* const kCornerX = "corner_x";
inline const char* const kCornerY = "corner_y";
inline const char* const kCornerZ = "corner_z";
inline const char* const kCylinderRadius = "cylinder_radius";

/// Below this |sin| of the angle between the cylinder's axis and the edge,
/// or of the elevation of their common normal, the contact direction is
/// undefined (axis along the edge) or ambiguous (cylinder beside the edge
/// rather than on it).
inline constexpr double kMinDirectionSine = 1e-6;

/// Unit direction, in W, from the edge line (along e_x) to the cylinder's
/// axis a = R e_z, the common normal of the two lines: d = +-(e_x x a)/|e_x x a|,
/// the sign making d point up (the cylinder lies on the edge, not under it).
/// The contact point on the side is then axis - r d. Returns false where d is
/// undefined or ambiguous.
inline bool edge_to_axis_direction(const PoseView& pose, Eigen::Vector3d& d) {
  const Eigen::Vector3d a = sdk::rotation(pose).col(2);
  const Eigen::Vector3d n = Eigen::Vector3d::UnitX().cross(a);  // (0, -a_z, a_y)
  const double length = n.norm();
  if (!(length > kMinDirectionSine) || !(std::abs(n.z()) > kMinDirectionSine * length))
    return false;
  d = (n.z() > 0 ? n : -n) / length;
  return true;
}

}  // namespace contactid::cylinder
