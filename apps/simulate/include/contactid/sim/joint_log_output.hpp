// The simulator's insertion written as a joint log: the exact tool poses are
// put through the inverse kinematics of a URDF chain (KDL), and Gaussian
// encoder noise is added to every joint reading. The pose outputs are not
// touched by this.
//
// Placement: the simulator's world frame W is the chain's base link (DESIGN.md
// section 1: W is the world / robot base), so the task must lie in the arm's
// workspace in that frame. The default insertion (hole at (0.30, 0.05), surface
// at z = 0.05, peg pointing down) does for examples/robot/ur5_like.urdf.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>

#include "contactid/robot/joint_log.hpp"
#include "contactid/sim/simulate.hpp"

namespace contactid::sim {

struct JointLogRequest {
  std::string urdf;
  std::string base;
  std::string tool;
  Eigen::Isometry3d tool_offset = Eigen::Isometry3d::Identity();  ///< T_tool_G
  std::optional<Eigen::VectorXd> ik_seed;  ///< first sample's start; default below
  double joint_noise = 0.0;                ///< std per joint, rad (m for prismatic)
};

/// Joint values of result.exact (solved from sample to sample, the first from
/// request.ik_seed or, without one, from the middle of the joint limits, then a
/// fixed list of other starts), plus N(0, joint_noise^2) per joint and sample
/// from std::mt19937_64 seeded with (config.seed, "joint"), a stream of its own
/// so that the pose noise of the other outputs does not change.
/// \throw ConfigError for the URDF, InputError when a pose cannot be reached.
robot::JointLog simulate_joint_log(const SimResult& result, const JointLogRequest& request);

}  // namespace contactid::sim
