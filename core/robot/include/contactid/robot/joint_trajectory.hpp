// Joint logs to pose streams (forward kinematics) and back (inverse
// kinematics, for the simulator), so that everything after the input stage
// works on the Trajectory it always did.
#pragma once

#include <Eigen/Core>

#include "contactid/pose.hpp"
#include "contactid/robot/joint_log.hpp"
#include "contactid/robot/kinematic_chain.hpp"

namespace contactid::robot {

/// T_base_G of every sample, with the log's times, lines and labels; the
/// source is the log's file.
Trajectory to_trajectory(const KinematicChain& chain, const JointLog& log);

/// The joint values that reproduce every pose of `poses` (taken as T_base_G),
/// each solved from the previous sample's solution, the first from `seed`, so
/// that the arm stays on one branch. Labels and times are copied.
/// \throw InputError(poses.source, sample line, ...) naming the sample's time
///        when no solution is found (out of reach, or a singularity crossed)
///        or when the solution jumps by more than `max_step` rad in a sample.
JointLog to_joint_log(const KinematicChain& chain, const Trajectory& poses,
                      const Eigen::VectorXd& seed, double max_step = 0.2);

}  // namespace contactid::robot
