// The simulated session as a sequence of phases, each an exact pose function
// of the time since the phase began. simulate() samples it; tests evaluate it
// directly (e.g. both sides of every boundary).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string_view>
#include <vector>

#include "contactid/sim/config.hpp"
#include "contactid/sim/imperfections.hpp"

namespace contactid::sim {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< R_WG
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< origin of G in W
};

enum class State { free, c1, c2, c23, c4 };

/// "free", "c1", "c2", "c23", "c4": the labels written per sample.
std::string_view state_name(State state);

/// Where insertion k meets the hole.
struct InsertionGeometry {
  int index = 0;
  double heading = 0.0;                                 ///< psi_k
  Eigen::Vector3d approach = Eigen::Vector3d::UnitX();  ///< u = (cos psi_k, sin psi_k, 0)
  Eigen::Vector3d near_rim = Eigen::Vector3d::Zero();   ///< H2 = (cx, cy, h) - R_h u
  Eigen::Vector2d far_wall = Eigen::Vector2d::Zero();   ///< P3 = (cx, cy) + R_h u
};

InsertionGeometry insertion_geometry(const SimConfig& config, int k);

/// Contact-phase poses at time tau in [0, duration] of the phase, spin angle phi.
/// c1: lowest rim point on the surface, sliding to H2 (its end is c2's start).
Pose c1_pose(const SimConfig& config, const InsertionGeometry& ins, double tau, double phi);
/// c2: H2 on the underside generator, axial w from 0 to w(theta23), w <= 0.
/// With a rim slip the contact is the rim point turned from H2 by
/// rim_slip_angle() about the hole axis instead (imperfections.hpp).
Pose c2_pose(const SimConfig& config, const InsertionGeometry& ins, double tau, double phi,
             const PhaseImperfections& imperfections = {});
/// c23: c2's incidence plus the leading rim point on the wall at P3.
Pose c23_pose(const SimConfig& config, const InsertionGeometry& ins, double tau, double phi);

/// c4 probe: the peg tilted away from the hole (heading psi_k + pi), its tip
/// rim crossing the surface plane at two points, the farther from the hole
/// axis on the near hole rim, the other inside, the arc between them below
/// the surface and inside the hole.
Pose c4_pose(const SimConfig& config, const InsertionGeometry& ins, double tau, double phi);

/// Smooth 6-DOF transfer: position minimum-jerk from `from` to `to` plus a bump
/// that lifts the middle `lift` above the higher end; orientation slerp (minimum
/// jerk in time) times a bump-shaped rotation of peak `wobble` about an axis
/// orthogonal to the slerp axis. Exactly `from` at 0 and `to` at duration.
struct FreeMotion {
  Pose from;
  Pose to;
  double duration = 1.0;
  double lift = 0.0;
  double wobble = 0.0;

  Pose at(double tau) const;
};

struct Phase {
  State state = State::free;
  int insertion = -1;                ///< -1 for free phases
  double t_begin = 0.0;              ///< s
  double duration = 0.0;             ///< s
  double phi_begin = 0.0;            ///< spin angle at the start, rad
  bool spinning = false;             ///< phi grows at spin_rate through the phase
  FreeMotion free;                   ///< used when state == free
  PhaseImperfections imperfections;  ///< contact phases; all zero unless configured
};

class Timeline {
 public:
  /// \throw ConfigError when the config is invalid (see validate()).
  explicit Timeline(const SimConfig& config);

  const std::vector<Phase>& phases() const { return phases_; }
  const std::vector<InsertionGeometry>& insertions() const { return insertions_; }
  double duration() const;
  /// Pose of phase i at tau (clamped to [0, duration]), imperfections included.
  Pose pose(std::size_t i, double tau) const;
  /// True while a bounce of phase i has lifted the peg off at tau.
  bool in_bounce(std::size_t i, double tau) const;

 private:
  SimConfig config_;
  std::vector<InsertionGeometry> insertions_;
  std::vector<Phase> phases_;
};

}  // namespace contactid::sim
