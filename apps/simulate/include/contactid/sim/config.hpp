// Every setting of the peg-in-hole simulator, in SI units (metres, seconds,
// radians, radians per second). The defaults are the reference insertion of
// DESIGN.md section 3 (the one its Cramér-Rao figures were measured on).
#pragma once

#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

namespace contactid::sim {

inline constexpr double kDeg = std::numbers::pi / 180.0;
/// The highest sampling rate accepted, in Hz.
inline constexpr double kMaxRate = 10000.0;

struct SimConfig {
  // Geometry (DESIGN.md section 1 names).
  double peg_radius = 0.005;     ///< r
  double peg_length = 0.1;       ///< L, tool origin to tip face along the peg axis
  double surface_height = 0.05;  ///< h
  double hole_center_x = 0.30;   ///< cx
  double hole_center_y = 0.05;   ///< cy
  double hole_radius = 0.0055;   ///< R_h, must exceed r

  // Sampling and sensor noise.
  double rate = 50.0;              ///< Hz, in (0, kMaxRate]
  double position_noise = 0.0;     ///< std per axis, m
  double orientation_noise = 0.0;  ///< std per axis of the rotation vector, rad
  std::uint64_t seed = 1;
  int insertions = 1;

  // Approach headings: insertion k comes from psi_k = heading + k * heading_step.
  double heading = 0.0;
  double heading_step = 120.0 * kDeg;

  // c1: tip rim sliding on the surface towards the hole.
  double c1_duration = 3.0;
  double tilt = 15.0 * kDeg;                  ///< theta1, mean tilt from vertical
  double rocking_amplitude = 6.0 * kDeg;      ///< A1
  int rocking_cycles = 2;                     ///< n1, whole cycles so c1 ends at theta1
  double c1_heading_amplitude = 10.0 * kDeg;  ///< B1
  int c1_heading_cycles = 1;                  ///< m1
  double approach_distance = 0.02;            ///< D, slide length ending at the near rim
  double lateral_wiggle = 0.003;              ///< W1, sideways excursion of the slide

  // c2: pivoting on the near hole rim.
  double c2_duration = 2.0;
  double c2_heading_amplitude = 5.0 * kDeg;  ///< B2 (limited, see effective_ below)
  int c2_heading_cycles = 1;                 ///< m2
  /// Where the peg's side meets the rim contact in c2. false (the paper's
  /// model, which the c2 rows assume): on the underside generator whatever
  /// the heading, a fixed line of the peg. Under heading changes or rim slip
  /// that is not a physical contact: the rim beside the contact cuts into the
  /// peg (by ~0.2 mm at the default B2 of 5 deg, r 5 mm, R_h 5.5 mm). true: the
  /// side is tangent to the rim at the contact, so the contact generator
  /// turns with the heading (what a real peg does, and what the exact
  /// conditions of ContactModel::exact_residual describe).
  bool exact_rim_tangency = false;

  // c23: uprighting with the leading tip point on the far wall.
  double c23_duration = 3.0;
  double c23_start_tilt = 12.0 * kDeg;  ///< theta23 (limited, see effective_ below)
  double end_tilt = 2.0 * kDeg;         ///< theta_end

  // c4 probe, off unless c4_duration > 0: before each insertion's c1 the
  // operator rests the tip rim on the near hole rim with the peg tilted away
  // from the hole, its lowest rim point leading, just inside the hole: one
  // point of the tip rim on one point of the hole rim (paper eq. 8). Free
  // motion (free_between_duration) then carries the peg on to c1.
  double c4_duration = 0.0;                   ///< 0: no probe
  double c4_tilt = 15.0 * kDeg;               ///< mean tilt from vertical
  double c4_rocking_amplitude = 5.0 * kDeg;   ///< tilt oscillation, one cycle
  double c4_heading_amplitude = 10.0 * kDeg;  ///< heading about the hole's direction, two cycles
  double c4_depth = 2e-4;                     ///< mean depth of the lowest rim point below h, m
  double c4_depth_amplitude = 1e-4;           ///< its oscillation, three cycles, m
  /// Mean offset, along the chord through the tip rim's two crossings of the
  /// surface plane, of the chord's midpoint from the hole axis, m: the
  /// crossing on that side is on the hole rim, the other inside (at 0 both
  /// would touch: two contacts, not one).
  double c4_lateral = 1e-3;
  double c4_lateral_amplitude = 5e-4;  ///< its oscillation, one cycle, m

  // Free motion between contacts.
  double free_start_duration = 1.0;    ///< 0 skips the phase
  double free_between_duration = 1.5;  ///< 0 skips the phase
  double free_end_duration = 1.0;      ///< 0 skips the phase
  double free_lift = 0.03;             ///< mid-course rise above the higher end, m
  double free_wobble = 3.0 * kDeg;     ///< extra rotation about a second axis, peak
  double retreat_height = 0.04;        ///< start/end pose above the first/last contact, m
  double retreat_tilt = 4.0 * kDeg;    ///< and rotated this much off it

  // Spin about the peg axis.
  double spin_rate = 0.0;   ///< rad/s during c2 and c23
  bool spin_in_c1 = false;  ///< spin during c1 too

  // Imperfections of a real insertion (imperfections.hpp); all off by default,
  // which leaves the exact kinematics above.
  double compliance = 0.0;        ///< peak depth the peg presses into its contacts, m
  double bounce_rate = 0.0;       ///< expected bounces per second of c1 and c2
  double bounce_duration = 0.03;  ///< s, the contact lost and the sample labelled free
  double bounce_height = 2e-4;    ///< peak lift of a bounce, m
  double rim_slip = 0.0;          ///< peak slide of the c2 rim contact along the rim, m

  // Misalignments, each within kMaxMisalignment, all 0 by default. The motion
  // above is built in the upright environment frame E for the peg frame G'; the
  // reported pose is (R_e R R_g^T, c + R_e (p - c)) with c = (cx, cy, h), R_e =
  // exp([hole_tilt_x, hole_tilt_y, 0]^), R_g = exp([grasp_tilt_x, grasp_tilt_y, 0]^).
  double hole_tilt_x = 0.0;   ///< hole axis tilt about W x, rad (environment turned about c)
  double hole_tilt_y = 0.0;   ///< hole axis tilt about W y, rad
  double grasp_tilt_x = 0.0;  ///< peg axis tilt in the tool frame about G x, rad (R_WG' = R_WG R_g)
  double grasp_tilt_y = 0.0;  ///< peg axis tilt in the tool frame about G y, rad
};

/// Half the chord between the tip rim's two crossings of the surface plane
/// at the c4 probe's deepest and least tilted: the largest it gets.
double max_c4_half_chord(const SimConfig& config);

/// The largest |hole_tilt_*| and |grasp_tilt_*| accepted.
inline constexpr double kMaxMisalignment = 10.0 * kDeg;

/// The c23 start tilt actually used: min(c23_start_tilt, 0.9 acos(r / R_h)).
/// Above acos(r / R_h) the leading tip point would be above the surface while
/// touching the far wall (the exact form of the small-angle bound
/// sqrt(2 (R_h - r) / R_h)).
double effective_c23_start_tilt(const SimConfig& config);

/// The c2 heading amplitude actually used: min(B2, 0.9 acos(r / R_h)). Beyond
/// acos(r / R_h) the leading tip point would have to cross the far wall while the
/// underside stays on the near rim (w would turn positive).
double effective_c2_heading_amplitude(const SimConfig& config);

/// The largest rim_slip accepted: the rim contact may turn by at most
/// 0.9 acos(r / R_h) minus the c2 heading amplitude, so that the heading
/// relative to the contact's radius stays within the c2 bound above.
double max_rim_slip(const SimConfig& config);

/// All violated rules, one message each ("rate: 0 must be in (0, 10000] Hz"),
/// empty when the config is usable. Checks every setting in one pass.
/// A real-valued setting by the name the errors and the truth JSON give it.
struct RealSetting {
  const char* name;
  double SimConfig::*member;
};

/// Every double of SimConfig, once: config_errors checks each is finite and
/// config_to_json writes each, so that a new setting is listed in one place.
std::span<const RealSetting> real_settings();

std::vector<std::string> config_errors(const SimConfig& config);

/// \throw contactid::ConfigError(source, 0, all messages joined by "; ") when
///        config_errors() is not empty.
void validate(const SimConfig& config, const std::string& source = "simulator config");

}  // namespace contactid::sim
