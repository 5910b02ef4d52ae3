// The contact phases' poses. Each builds R from its angles and then solves
// the phase's contact condition for p, so the condition holds to rounding.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "contactid/sim/peg_kinematics.hpp"
#include "contactid/sim/profiles.hpp"
#include "contactid/sim/timeline.hpp"

namespace contactid::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The peg's outward normal, in M, where its side touches the rim at H2
// tangentially: normal to the peg's axis d and to the rim's tangent t at H2,
// pointing out of the hole (the axis is on the hole's side of the rim).
Eigen::Vector3d tangent_contact_normal(const SimConfig& c, const InsertionGeometry& ins,
                                       const Eigen::Matrix3d& R) {
  const Eigen::Vector3d centre(c.hole_center_x, c.hole_center_y, c.surface_height);
  const Eigen::Vector3d radial = (ins.near_rim - centre) / c.hole_radius;
  const Eigen::Vector3d t(-radial.y(), radial.x(), 0.0);
  Eigen::Vector3d n = R.col(2).cross(t).normalized();
  if (n.dot(radial) < 0) n = -n;
  return R.transpose() * n;
}

// Pose with the contact generator through H2 at axial position w: the
// underside one, or the tangent one (SimConfig::exact_rim_tangency).
Pose on_near_rim(const SimConfig& c, const InsertionGeometry& ins, const Eigen::Matrix3d& R,
                 double w) {
  const Eigen::Vector3d normal =
      c.exact_rim_tangency ? tangent_contact_normal(c, ins, R) : lowest_rim_direction(R);
  const Eigen::Vector3d q_m = c.peg_radius * normal + w * Eigen::Vector3d::UnitZ();
  return Pose{R, tool_position(R, c.peg_length, q_m, ins.near_rim)};
}

}  // namespace

InsertionGeometry insertion_geometry(const SimConfig& c, int k) {
  InsertionGeometry g;
  g.index = k;
  g.heading = c.heading + k * c.heading_step;
  g.approach = Eigen::Vector3d(std::cos(g.heading), std::sin(g.heading), 0.0);
  const Eigen::Vector3d centre(c.hole_center_x, c.hole_center_y, c.surface_height);
  g.near_rim = centre - c.hole_radius * g.approach;
  g.far_wall = centre.head<2>() + c.hole_radius * g.approach.head<2>();
  return g;
}

Pose c1_pose(const SimConfig& c, const InsertionGeometry& ins, double tau, double phi) {
  const double x = tau / c.c1_duration;
  const double theta = c.tilt + c.rocking_amplitude * std::sin(kTwoPi * c.rocking_cycles * x);
  const double psi =
      ins.heading + c.c1_heading_amplitude * std::sin(kTwoPi * c.c1_heading_cycles * x);
  const Eigen::Matrix3d R = peg_orientation(psi, theta, phi);
  const Eigen::Vector3d across(-ins.approach.y(), ins.approach.x(), 0.0);
  Eigen::Vector3d contact = ins.near_rim -
                            c.approach_distance * (1.0 - min_jerk(x)) * ins.approach +
                            c.lateral_wiggle * std::sin(std::numbers::pi * x) * across;
  contact.z() = c.surface_height;
  return Pose{R, tool_position(R, c.peg_length, c.peg_radius * lowest_rim_direction(R), contact)};
}

Pose c2_pose(const SimConfig& c, const InsertionGeometry& ins, double tau, double phi,
             const PhaseImperfections& imperfections) {
  const double x = tau / c.c2_duration;
  const double s = min_jerk(x);
  const double theta = c.tilt + s * (effective_c23_start_tilt(c) - c.tilt);
  const double delta =
      effective_c2_heading_amplitude(c) * std::sin(kTwoPi * c.c2_heading_cycles * x);
  // The rim contact, slid by eps along the rim from H2 (eps = 0 unless the
  // operator lets it slide); the heading relative to its radius is delta - eps.
  const double eps = rim_slip_angle(c, imperfections, x);
  InsertionGeometry at = ins;
  const Eigen::Vector3d centre = ins.near_rim + c.hole_radius * ins.approach;
  at.near_rim = centre - c.hole_radius * Eigen::Vector3d(std::cos(ins.heading + eps),
                                                         std::sin(ins.heading + eps), 0.0);
  // Leading point's horizontal offset from the contact along the heading is 2 r
  // cos(theta) - w sin(theta); this w blends it from its free value (w = 0) to
  // 2 R_h cos(delta - eps), the far wall seen along the current heading,
  // reaching c23's w(theta23) at s = 1.
  const double w =
      s * (2.0 * c.peg_radius * std::cos(theta) - 2.0 * c.hole_radius * std::cos(delta - eps)) /
      std::sin(theta);
  return on_near_rim(c, at, peg_orientation(ins.heading + delta, theta, phi), w);
}

Pose c23_pose(const SimConfig& c, const InsertionGeometry& ins, double tau, double phi) {
  const double x = tau / c.c23_duration;
  const double theta23 = effective_c23_start_tilt(c);
  const double theta = theta23 + min_jerk(x) * (c.end_tilt - theta23);
  const double w = c23_axial_offset(c.peg_radius, c.hole_radius, theta);
  return on_near_rim(c, ins, peg_orientation(ins.heading, theta, phi), w);
}

Pose c4_pose(const SimConfig& c, const InsertionGeometry& ins, double tau, double phi) {
  const double x = tau / c.c4_duration;
  const double theta = c.c4_tilt + c.c4_rocking_amplitude * std::sin(kTwoPi * x);
  const double psi =
      ins.heading + std::numbers::pi + c.c4_heading_amplitude * std::sin(2.0 * kTwoPi * x);
  const double depth = c.c4_depth + c.c4_depth_amplitude * std::sin(3.0 * kTwoPi * x);
  const double lateral = c.c4_lateral + c.c4_lateral_amplitude * std::cos(kTwoPi * x);
  const Eigen::Matrix3d R = peg_orientation(psi, theta, phi);
  // The tip rim's height about the tip centre is -r s cos(a - a_low), s =
  // sin(theta): with the lowest point `depth` below h, it crosses h at
  // a_low +- half, cos(half) = 1 - depth / (r s). The crossings' chord is
  // level, along R m_perp.
  const Eigen::Vector3d m_low = lowest_rim_direction(R);
  const Eigen::Vector3d m_perp(-m_low.y(), m_low.x(), 0.0);
  const double s = std::hypot(R(2, 0), R(2, 1));
  const double half = std::acos(1.0 - depth / (c.peg_radius * s));
  const Eigen::Vector3d low = R * m_low;
  const Eigen::Vector2d along = (R * m_perp).head<2>();
  // The chord's midpoint `lateral` along it from the hole axis and on the
  // near rim's side, so that its + end is on the rim and its - end inside.
  const double half_chord = c.peg_radius * std::sin(half);
  const double reach = lateral + half_chord;
  Eigen::Vector2d across(-along.y(), along.x());
  if (across.dot(-ins.approach.head<2>()) < 0.0) across = -across;
  const Eigen::Vector2d centre(c.hole_center_x, c.hole_center_y);
  const Eigen::Vector2d midpoint =
      centre + lateral * along + std::sqrt(c.hole_radius * c.hole_radius - reach * reach) * across;
  const Eigen::Vector2d tip_xy = midpoint - c.peg_radius * std::cos(half) * low.head<2>();
  const Eigen::Vector3d tip(tip_xy.x(), tip_xy.y(), c.surface_height - depth + c.peg_radius * s);
  return Pose{R, tool_position(R, c.peg_length, Eigen::Vector3d::Zero(), tip)};
}

}  // namespace contactid::sim
