#include "contactid/robot/joint_input.hpp"

#include "contactid/robot/joint_limits.hpp"
#include "contactid/robot/joint_trajectory.hpp"
#include "contactid/robot/robot_task.hpp"

namespace contactid::robot {

JointInputs read_joint_inputs(const std::filesystem::path& urdf, const std::string& base,
                              const std::string& tool, const std::vector<std::string>& files,
                              const TaskConfig& task) {
  JointInputs in{load_kinematic_chain(urdf, base, tool), {}, {}, {}, std::nullopt, std::nullopt};
  if (task.robot) in.chain.set_tool_offset(tool_offset_of(*task.robot));
  // The noise entries are checked before any log is read: a misspelt joint
  // is the task file's problem, whatever the logs hold.
  in.joint_std = joint_noise_of(task, in.chain);
  for (const std::string& file : files) {
    in.logs.push_back(read_joint_csv(file, in.chain.joint_names()));
    for (auto& w : joint_limit_warnings(in.chain, in.logs.back()))
      in.warnings.push_back(std::move(w));
    in.poses.push_back(to_trajectory(in.chain, in.logs.back()));
  }
  if (in.joint_std) in.noise = propagate_joint_noise(in.chain, in.logs, *in.joint_std);
  return in;
}

std::optional<NoiseSettings> pipeline_noise(const TaskConfig& task, const JointInputs& inputs) {
  if (task.noise) return task.noise;
  if (!inputs.noise) return std::nullopt;
  const PoseNoise& n = inputs.noise->isotropic;
  if (!(n.position_std > 0.0) || !(n.orientation_std > 0.0)) return std::nullopt;
  return NoiseSettings{n.position_std, n.orientation_std};
}

}  // namespace contactid::robot
