// The state behind KinematicChain: the KDL chain as the URDF gives it, and the
// same chain with the tool offset appended as a fixed segment, so that FK,
// the Jacobian and IK all work at G's origin without further bookkeeping.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>

#include "contactid/robot/kinematic_chain.hpp"

namespace contactid::robot {

struct KinematicChain::Impl {
  std::string source;
  std::string base;
  std::string tool;
  std::vector<JointInfo> joints;
  KDL::Chain robot_chain;  ///< base -> tool, exactly as the URDF says
  KDL::Chain chain;        ///< robot_chain, then tool -> G
  Eigen::Isometry3d tool_offset = Eigen::Isometry3d::Identity();

  void rebuild_with_offset();
};

KDL::Frame to_kdl(const Eigen::Isometry3d& pose);
Eigen::Isometry3d to_eigen(const KDL::Frame& frame);

}  // namespace contactid::robot
