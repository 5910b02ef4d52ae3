// contactid's kinematically exact peg-in-hole simulator.
//
// Motion model (frames and names of DESIGN.md section 1; angles in radians):
//
//   Orientation R(psi, theta, phi) = Rz(psi) Ry(-theta) Rx(pi) Rz(phi): the peg
//   axis d = R e_z = (sin theta cos psi, sin theta sin psi, -cos theta) is tilted
//   theta from vertical with the tip leading towards u = (cos psi, sin psi, 0);
//   phi spins the peg about its axis. m_low = -(a31, a32, 0) / hypot(a31, a32) is
//   the rim point lowest in W (the trailing one), m_high = -m_low the leading one.
//   Every contact pose is R from the angles, then p = target - R (q_m + L e_z), so
//   the contact conditions hold to rounding.
//
//   Insertion k approaches from heading psi_k = heading + k heading_step; its near
//   rim point H2 = (cx, cy, h) - R_h u_k and far wall line P3 = (cx, cy) + R_h u_k.
//   One insertion is c1 -> c2 -> c23, preceded and followed by free motion:
//
//   free  smooth 6-DOF transfer (FreeMotion) from the previous pose to the next
//         phase's start; the first starts retreat_height above and retreat_tilt
//         off the first c1 pose, the last ends so relative to the last c23 pose.
//   c1    theta = tilt + A1 sin(2 pi n1 x), psi = psi_k + B1 sin(2 pi m1 x),
//         x = tau / T1; lowest rim point at (H2 - D (1 - mj(x)) u_k + W1 sin(pi x)
//         v_k) with height h (v_k = u_k turned +90 deg, mj = minimum jerk).
//   c2    pivot about the vertical through H2: theta = theta1 + mj(x) (theta23 -
//         theta1), psi = psi_k + delta, delta = B2 sin(2 pi m2 x), H2 = lowest
//         rim point + w d with w = mj(x) (2 r cos theta - 2 R_h cos delta) /
//         sin theta <= 0. This w keeps the leading point's horizontal offset from
//         H2 between 2 r cos theta and 2 R_h cos delta (never through the far
//         wall) and ends at w(theta23) of c23.
//   c23   psi = psi_k, theta = theta23 + mj(x) (theta_end - theta23), w(theta) =
//         (2 r cos theta - 2 R_h) / sin theta: the underside stays on H2 and the
//         leading point's horizontal position is P3 (see c23_axial_offset()).
//   Spin: phi grows at spin_rate during c2 and c23 (and c1 with spin_in_c1),
//   and is carried unchanged through the other phases.
//
//   Imperfections (imperfections.hpp, off by default), added to the contact
//   poses above, each drawn per contact phase from mt19937_64(seed ^
//   0x9e3779b97f4a7c15), apart from the noise stream:
//   compliance  p += delta(t) n: the peg presses into its contacts by delta in
//         [0, compliance] (three sinusoids at 0.5, 1.3, 2.9 Hz with random
//         phases, ramped from 0 over the first and last 30 ms of the phase)
//         along n = -z (c1), the peg side's outward normal R m_low at the rim
//         (c2), their bisector with the far wall's normal u (c23; near upright
//         the two walls are nearly opposite, so each contact then penetrates
//         by only delta sqrt((1 + n2 . u) / 2)).
//   bounces  in c1 and c2, Poisson at bounce_rate, bounce_duration long, at
//         least 0.1 s from the phase ends: p += bounce_height sin^2 e_z. The
//         samples strictly inside are labelled free; the truth lists them
//         under "bounces", the phases stay the segments.
//   rim slip  in c2 the rim contact slides along the rim by rim_slip (random
//         sign, 0.5-1 of it) sin^2(pi x) and back: the operator does not pivot
//         about a fixed rim point as the paper anticipates.
//
//   Misalignments (config.hpp, 0 by default): everything above is the pose
//   (R, p) of the peg frame G' in the upright environment E. The pose reported
//   (exact, and the one the noise is added to) is (R_e R R_g^T, c + R_e (p - c)):
//   the environment turned by R_e = exp([hole_tilt_x, hole_tilt_y, 0]^) about
//   the hole centre c = (cx, cy, h) on the surface, and the tool frame G with
//   R_WG' = R_WG R_g, R_g = exp([grasp_tilt_x, grasp_tilt_y, 0]^), same origin.
//   Labels, segments and the truth's rim points (in E) are unchanged.
//
//   Phase boundaries are pose-continuous (velocities may jump at c1 starts).
//   Sampling: t_i = i / rate, from 0 to the total duration inclusive; sample i
//   belongs to the phase [t_begin, t_end) that contains t_i (the last sample to
//   the last phase). Noise after the exact pose: p += N(0, sigma_p^2 I3), R <- R
//   Exp(omega), omega ~ N(0, sigma_r^2 I3), drawn per sample in that order (3 +
//   3 draws, always, so one noise kind does not shift the other's stream) from
//   std::mt19937_64(seed) through std::normal_distribution<double>.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "contactid/pose.hpp"
#include "contactid/sim/config.hpp"
#include "contactid/sim/timeline.hpp"

namespace contactid::sim {

/// One phase as it was sampled. t_begin/t_end are the phase's nominal
/// boundaries; first_index..last_index (inclusive) the samples inside it.
struct Segment {
  std::string state;
  int insertion = -1;  ///< -1 for free phases
  double t_begin = 0.0;
  double t_end = 0.0;
  std::size_t first_index = 0;
  std::size_t last_index = 0;
};

/// A bounce as it was sampled: the contact lost between t_begin and t_end,
/// its samples labelled free inside a phase of state `state`.
struct BounceTruth {
  std::string state;
  int insertion = -1;
  double t_begin = 0.0;
  double t_end = 0.0;
};

struct Truth {
  /// DESIGN.md names in its order: peg_radius, peg_length, surface_height,
  /// hole_center_x, hole_center_y, hole_radius; then, only when one of them is
  /// not 0, hole_tilt_x, hole_tilt_y, grasp_tilt_x, grasp_tilt_y (rad).
  std::vector<std::pair<std::string, double>> parameters;
  std::vector<Segment> segments;  ///< the phases; bounces inside them are in `bounces`
  std::vector<BounceTruth> bounces;
  std::vector<InsertionGeometry> insertions;  ///< H2 (near_rim) and P3 (far_wall)
  double c23_start_tilt = 0.0;                ///< effective theta23
  double c2_heading_amplitude = 0.0;          ///< effective B2
};

struct SimResult {
  SimConfig config;
  Trajectory trajectory;  ///< noisy poses with labels; source "simulated"
  Trajectory exact;       ///< the same samples before noise
  Truth truth;
};

/// \throw ConfigError when the config is invalid (config_errors() lists why).
SimResult simulate(const SimConfig& config);

/// {"parameters": {name: value}, "segments": [{state, insertion, t_begin, t_end,
/// first_index, last_index}], "rim_points": [{"state": "c2"|"c3", "insertion": k,
/// "point": [x, y]}], "bounces": [{state, insertion, t_begin, t_end}], "insertions": [{insertion,
/// heading, near_rim, far_wall}], "noise": {position_std, orientation_std}, "seed", "sample_count",
/// "duration", "effective": {c23_start_tilt, c2_heading_amplitude}, "config": {every SimConfig
/// field by its member name, SI units}}.
nlohmann::json truth_to_json(const SimResult& result);

/// Every SimConfig field by its member name (SI units, radians).
nlohmann::json config_to_json(const SimConfig& config);

}  // namespace contactid::sim
