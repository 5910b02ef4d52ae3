// Exact peg kinematics in the DESIGN.md section 1 frames: tool pose T_WG =
// [R p], peg frame M = G translated by L along G's z, tip face z_m = 0, tip rim
// x_m^2 + y_m^2 = r^2. A point q_m of M is at p + R (q_m + L e_z) in W.
#pragma once

#include <Eigen/Core>

namespace contactid::sim {

/// R(psi, theta, phi) = Rz(psi) Ry(-theta) Rx(pi) Rz(phi). The peg axis in W is
/// d = R e_z = (sin theta cos psi, sin theta sin psi, -cos theta): tilted by theta
/// from vertical, the tip leading horizontally towards (cos psi, sin psi); phi
/// spins the peg about its own axis.
Eigen::Matrix3d peg_orientation(double psi, double theta, double phi);

/// Unit direction in M (z = 0) of the rim point lowest in W: -(a31, a32, 0) / s,
/// s = hypot(a31, a32). The highest (leading) rim point is its negative.
/// Requires a tilted peg (s > 0).
Eigen::Vector3d lowest_rim_direction(const Eigen::Matrix3d& R);

/// p + R (q_m + L e_z).
Eigen::Vector3d to_world(const Eigen::Matrix3d& R, const Eigen::Vector3d& p, double peg_length,
                         const Eigen::Vector3d& q_m);

/// The tool position that puts body point q_m at `target` for orientation R:
/// target - R (q_m + L e_z).
Eigen::Vector3d tool_position(const Eigen::Matrix3d& R, double peg_length,
                              const Eigen::Vector3d& q_m, const Eigen::Vector3d& target);

/// Axial position w <= 0 of the near rim on the peg's underside generator in c23:
/// w = (2 r cos theta - 2 R_h) / sin theta. With the underside at H2 = C - R_h u,
/// the leading rim point is at H2 - w sin(theta) u + 2 r cos(theta) u horizontally,
/// which is C + R_h u exactly for this w.
double c23_axial_offset(double peg_radius, double hole_radius, double theta);

/// acos(r / R_h): the tilt above which c23's leading point would rise above the
/// surface (its height relative to h is 2 (r - R_h cos theta) / sin theta).
double max_c23_tilt(double peg_radius, double hole_radius);

}  // namespace contactid::sim
