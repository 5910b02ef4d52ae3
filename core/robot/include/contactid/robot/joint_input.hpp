// The estimator's joint-input stage in one call: load the chain, apply the
// task's tool offset, read every joint log, check the limits, run forward
// kinematics, and propagate the joint noise. What comes out is the list of
// pose streams the pipeline has always taken.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "contactid/pose.hpp"
#include "contactid/robot/joint_log.hpp"
#include "contactid/robot/joint_noise.hpp"
#include "contactid/robot/kinematic_chain.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid::robot {

struct JointInputs {
  KinematicChain chain;
  std::vector<JointLog> logs;
  std::vector<Trajectory> poses;      ///< T_base_G per log, same samples, lines, labels
  std::vector<std::string> warnings;  ///< joint limits exceeded (joint_limits.hpp)
  /// Present when the task gives robot.joint_noise.
  std::optional<Eigen::VectorXd> joint_std;
  std::optional<PropagatedNoise> noise;
};

/// \throw ConfigError for the URDF or the robot block, InputError for a log.
JointInputs read_joint_inputs(const std::filesystem::path& urdf, const std::string& base,
                              const std::string& tool, const std::vector<std::string>& files,
                              const TaskConfig& task);

/// The noise the pipeline should use: the task's `noise:` when given (it is
/// the user's statement about the poses), else the propagated joint noise
/// reduced to isotropic stds, else none (estimated from the data). A
/// propagated std of 0 (every joint noiseless) is no model: none.
std::optional<NoiseSettings> pipeline_noise(const TaskConfig& task, const JointInputs& inputs);

}  // namespace contactid::robot
