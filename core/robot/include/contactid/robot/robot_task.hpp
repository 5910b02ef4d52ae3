// The task file's `robot:` block applied to a loaded chain: the tool offset as
// a transform, and the joint noise as one std per joint of the chain.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "contactid/robot/kinematic_chain.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid::robot {

/// T_tool_G from robot.tool_offset (identity when absent).
Eigen::Isometry3d tool_offset_of(const RobotSettings& robot);

/// One std per joint of the chain, in chain order; nullopt when the task has
/// no robot.joint_noise. Every joint of the chain must be listed and every
/// listed name must be a joint of the chain.
/// \throw ConfigError(task file, line of the entry or of joint_noise, reason),
///        naming the chain's joints and, for a near miss, the likely one.
std::optional<Eigen::VectorXd> joint_noise_of(const TaskConfig& task, const KinematicChain& chain);

}  // namespace contactid::robot
