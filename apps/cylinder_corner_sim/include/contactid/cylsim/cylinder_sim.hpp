// The generator of the cylinder-on-a-box task (examples/cylinder_corner): a
// held cylinder that pivots on the box's top corner, then lies across its top
// edge, with kinematically exact contact and Gaussian pose noise.
//
// Geometry (plugins/cylinder_corner/cylinder_geometry.hpp): the cylinder's
// axis is G's z axis through G's origin, its radius r; the box's top corner
// is C, its top edge through C runs along W's x axis, the box lies at
// x <= C_x, y <= C_y, z <= C_z.
//
// Timeline: free (approach) -> corner -> free (move over) -> edge -> free
// (retreat). Free phases blend the neighbouring contact poses with a lift.
//   corner: R(t) = Rx(a(t)) Ry(b(t)) R_c, two oscillations about the corner;
//           the contact point (u, v, w(t)) of G stays at C, w slides.
//   edge:   R(t) = Rx(a(t)) Rz(b(t)) R_e: rocking about the edge and swinging
//           about the common normal keep the contact on one generator of the
//           cylinder; it slides along the axis (w) and along the edge (x).
// Noise: p + dp, R exp([omega]x), dp and omega Gaussian per axis.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "contactid/pose.hpp"

namespace contactid::cylsim {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct CylinderSimConfig {
  double cylinder_radius = 0.03;             // m
  Eigen::Vector3d corner{0.45, 0.10, 0.20};  // m, the box's top corner C in W
  double rate = 50.0;                        // samples per second
  double position_noise = 0.0;               // m, std per axis
  double orientation_noise = 0.0;            // rad, std per axis
  std::uint32_t seed = 1;
  double free_duration = 1.0;                // s, each free phase
  double corner_duration = 4.0;              // s
  double edge_duration = 4.0;                // s
  double grasp_offset = 0.15;                // m, G origin to the contact along the axis
  double pivot_amplitude = 12.0 * kDeg;      // corner: each oscillation's amplitude
  double edge_tilt = 20.0 * kDeg;            // edge: mean downward tilt of the axis beyond the edge
  double edge_rock_amplitude = 12.0 * kDeg;  // edge: rocking about the edge
  double edge_swing_amplitude = 15.0 * kDeg;  // edge: swing about the common normal
  double axial_slide = 0.02;                  // m, amplitude of the slide along the axis
  double edge_slide = 0.03;                   // m, amplitude of the slide along the edge
  double lift = 0.04;                         // m, height of the free moves

  /// Throws std::invalid_argument naming the first bad setting.
  void validate() const;
};

struct TruthSegment {
  std::string state;
  double t_begin = 0.0, t_end = 0.0;
  std::size_t first = 0, last = 0;  ///< sample indices, inclusive
};

struct CylinderSimResult {
  Trajectory noisy;  ///< with labels
  Trajectory exact;  ///< the same samples without noise, with labels
  std::vector<TruthSegment> segments;
  CylinderSimConfig config;
};

/// One exact pose of G.
struct Pose {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
};

/// The exact contact poses, s in [0, duration] seconds into the phase.
Pose corner_pose(const CylinderSimConfig& c, double s);
Pose edge_pose(const CylinderSimConfig& c, double s);

/// The whole timeline, sampled, labelled and with noise.
CylinderSimResult simulate_cylinder(const CylinderSimConfig& config);

/// {"parameters": {corner_x, corner_y, corner_z, cylinder_radius},
///  "segments": [...], "config": {...}}: the truth file contactid-estimate
/// --truth reads.
nlohmann::json truth_to_json(const CylinderSimResult& result);

}  // namespace contactid::cylsim
