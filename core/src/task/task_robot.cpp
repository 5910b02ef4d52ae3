// Reading of the `robot:` block (joint-angle input through a URDF): the fixed
// tool offset (gripper to G) and the joint encoder noise. Joint names are
// checked against the URDF later, once it is read (contactid/robot/robot_task.hpp).
#include <Eigen/Geometry>
#include <cmath>

#include "task_reading.hpp"

namespace contactid::task_detail {
namespace {

/// |norm - 1| up to which a typed quaternion (0.7071...) is normalised silently.
constexpr double kQuaternionTolerance = 1e-3;

/// A list of exactly `n` finite numbers.
std::optional<std::vector<double>> read_numbers(Context& ctx, const Entry& e, std::size_t n) {
  const std::string rule = "expected a list of " + std::to_string(n) + " numbers";
  if (!e.value.IsSequence() || e.value.size() != n) {
    ctx.problems.error(e.line, e.path,
                       rule + (e.value.IsSequence() ? ", got " + std::to_string(e.value.size())
                                                    : std::string(", e.g. [0, 0, 0.05]")));
    return std::nullopt;
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t line = node_line(e.value[i]) != 0 ? node_line(e.value[i]) : e.line;
    const auto v = read_number(ctx, e.value[i], line, e.path + "[" + std::to_string(i) + "]");
    if (!v) return std::nullopt;
    values.push_back(*v);
  }
  return values;
}

void read_tool_offset(Context& ctx, const Entry& section, RobotSettings& out) {
  static const std::vector<std::string> keys = {"position", "quaternion", "xyz", "rpy"};
  const std::vector<Entry> entries = read_map(ctx, section.value, section.line, section.path, keys);
  bool quaternion_style = false, rpy_style = false;
  for (const Entry& e : entries) {
    quaternion_style = quaternion_style || e.key == "position" || e.key == "quaternion";
    rpy_style = rpy_style || e.key == "xyz" || e.key == "rpy";
  }
  if (quaternion_style && rpy_style) {
    ctx.problems.error(section.line, section.path,
                       "give position + quaternion or xyz + rpy, not keys of both");
    return;
  }
  for (const Entry& e : entries) {
    if (e.key == "position" || e.key == "xyz") {
      if (auto v = read_numbers(ctx, e, 3))
        std::copy(v->begin(), v->end(), out.tool_position.begin());
    } else if (e.key == "quaternion") {
      const auto v = read_numbers(ctx, e, 4);
      if (!v) continue;
      const double norm =
          std::sqrt((*v)[0] * (*v)[0] + (*v)[1] * (*v)[1] + (*v)[2] * (*v)[2] + (*v)[3] * (*v)[3]);
      if (std::abs(norm - 1.0) > kQuaternionTolerance) {
        ctx.problems.error(
            e.line, e.path,
            "a quaternion [w, x, y, z] must have norm 1 (got " + format_number(norm) + ")");
        continue;
      }
      for (std::size_t i = 0; i < 4; ++i) out.tool_quaternion[i] = (*v)[i] / norm;
    } else if (e.key == "rpy") {
      const auto v = read_numbers(ctx, e, 3);
      if (!v) continue;
      // URDF's convention: roll about x, then pitch about y, then yaw about z,
      // all about the fixed axes, i.e. R = Rz(yaw) Ry(pitch) Rx(roll).
      const Eigen::Quaterniond q = Eigen::AngleAxisd((*v)[2], Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd((*v)[1], Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd((*v)[0], Eigen::Vector3d::UnitX());
      out.tool_quaternion = {q.w(), q.x(), q.y(), q.z()};
    }
  }
}

void read_joint_noise(Context& ctx, const Entry& section, RobotSettings& out) {
  if (!section.value.IsMap()) {
    ctx.problems.error(section.line, section.path,
                       "expected a mapping of joint name to noise std, e.g. "
                       "{shoulder_pan_joint: 1.0e-4}");
    return;
  }
  for (const Entry& e : read_map(ctx, section.value, section.line, section.path, {})) {
    if (!check_name(ctx, e.key, e.line, e.path)) continue;
    const auto v = read_number(ctx, e.value, e.line, e.path);
    if (!v) continue;
    if (*v < 0.0) {
      ctx.problems.error(e.line, e.path,
                         "a noise std must be at least 0 (got " + format_number(*v) + ")");
      continue;
    }
    out.joint_noise[e.key] = *v;
  }
}

}  // namespace

void read_robot(Context& ctx, const Entry& section, std::optional<RobotSettings>& out) {
  RobotSettings robot;
  robot.line = section.line;
  for (const Entry& e :
       read_map(ctx, section.value, section.line, section.path, {"tool_offset", "joint_noise"})) {
    if (e.key == "tool_offset") read_tool_offset(ctx, e, robot);
    if (e.key == "joint_noise") read_joint_noise(ctx, e, robot);
  }
  out = robot;
}

}  // namespace contactid::task_detail
