#include "contactid/robot/robot_task.hpp"

#include <algorithm>

#include "contactid/errors.hpp"

namespace contactid::robot {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool near_miss(const std::string& a, const std::string& b) {
  // One edit apart (insert, delete, substitute): the usual typo.
  if (a.size() > b.size() + 1 || b.size() > a.size() + 1) return false;
  std::size_t i = 0, j = 0, edits = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] == b[j]) {
      ++i, ++j;
      continue;
    }
    if (++edits > 1) return false;
    if (a.size() > b.size())
      ++i;
    else if (b.size() > a.size())
      ++j;
    else
      ++i, ++j;
  }
  return edits + (a.size() - i) + (b.size() - j) <= 1;
}

}  // namespace

Eigen::Isometry3d tool_offset_of(const RobotSettings& robot) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const auto& q = robot.tool_quaternion;
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T.translation() =
      Eigen::Vector3d(robot.tool_position[0], robot.tool_position[1], robot.tool_position[2]);
  return T;
}

std::optional<Eigen::VectorXd> joint_noise_of(const TaskConfig& task, const KinematicChain& chain) {
  if (!task.robot || task.robot->joint_noise.empty()) return std::nullopt;
  const auto& noise = task.robot->joint_noise;
  const std::vector<std::string> joints = chain.joint_names();
  for (const auto& [name, std] : noise) {
    if (std::find(joints.begin(), joints.end(), name) != joints.end()) continue;
    std::string reason = "'" + name + "' is not a joint of the chain " + chain.base() + " -> " +
                         chain.tool() + " in " + chain.source();
    for (const auto& j : joints)
      if (near_miss(name, j)) reason += "; did you mean '" + j + "'?";
    reason += " (joints: " + join(joints) + ")";
    throw ConfigError(task.source, task.line_of("robot.joint_noise." + name),
                      "robot.joint_noise." + name + ": " + reason);
  }
  Eigen::VectorXd stds(static_cast<Eigen::Index>(joints.size()));
  std::vector<std::string> missing;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const auto it = noise.find(joints[j]);
    if (it == noise.end())
      missing.push_back(joints[j]);
    else
      stds(static_cast<Eigen::Index>(j)) = it->second;
  }
  if (!missing.empty())
    throw ConfigError(task.source, task.line_of("robot.joint_noise"),
                      "robot.joint_noise: no std for joint" +
                          std::string(missing.size() > 1 ? "s " : " ") + join(missing) +
                          " of the chain (give every joint one; 0 for a noiseless joint)");
  return stds;
}

}  // namespace contactid::robot
