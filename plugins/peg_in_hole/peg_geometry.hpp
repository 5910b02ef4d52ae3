// Geometry shared by the peg-in-hole contact models (DESIGN.md sections 1, 3).
//
// The peg frame M has the axes of G and its origin L along G's z, at the
// centre of the tip face; the tip rim is x_m^2 + y_m^2 = r^2, z_m = 0. A point
// q_m of M is q_g = q_m + L e_z in G.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <span>

#include "contactid/plugin_sdk.hpp"

namespace contactid::peg {

inline const char* const kPegRadius = "peg_radius";
inline const char* const kPegLength = "peg_length";
inline const char* const kSurfaceHeight = "surface_height";

/// Below this horizontal component of the peg axis (|sin tilt|) the lowest
/// rim point is undefined: an upright peg touches along its whole rim.
inline constexpr double kMinTiltSine = 1e-9;

/// Direction, in M, of the tip rim's lowest point: the world's down direction
/// seen from the peg, projected onto the tip plane,
/// (cos a, sin a) = -(a31, a32) / hypot(a31, a32). The highest (leading) rim
/// point is the opposite direction. Returns false for an upright peg.
inline bool lowest_rim_direction(const PoseView& pose, Eigen::Vector3d& direction) {
  const double a31 = pose.rotation[6];
  const double a32 = pose.rotation[7];
  const double s = std::hypot(a31, a32);
  if (!(s > kMinTiltSine)) return false;
  direction = Eigen::Vector3d(-a31 / s, -a32 / s, 0.0);
  return true;
}

/// ContactModel::derive of the fixed-point variants: their contact point
/// (u, v, 0) lies on the rim, so peg_radius = hypot(u, v). u and v are the
/// model's first two coordinates; the jacobian's columns are
/// [parameters..., coordinates...].
inline void derive_radius_from_uv(std::size_t parameter_count, std::span<const double> coordinates,
                                  std::span<double> values, std::span<double> jacobian) {
  std::fill(jacobian.begin(), jacobian.end(), 0.0);
  const double u = coordinates[0], v = coordinates[1];
  const double radius = std::hypot(u, v);
  values[0] = radius;
  jacobian[parameter_count] = radius > 0 ? u / radius : 0.0;
  jacobian[parameter_count + 1] = radius > 0 ? v / radius : 0.0;
}

}  // namespace contactid::peg
