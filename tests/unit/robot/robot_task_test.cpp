// The task file's robot: block: what it reads, each error with its line, and
// the joint-noise checks against the chain (robot_task.hpp).
#include "contactid/robot/robot_task.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "contactid/errors.hpp"
#include "contactid/task/task_config.hpp"
#include "robot_test_support.hpp"

namespace contactid::robot {
namespace {

std::string example_task() {
  std::ifstream in(std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

/// The example task with `block` appended; the block's first line is
/// first_line() + 0.
struct Case {
  std::string text;
  std::size_t first_line;
  explicit Case(const std::string& block) {
    const std::string base = example_task();
    text = base + block;
    first_line = line_count(base) + 1;
  }
};

std::string error_of(const std::string& text) {
  try {
    parse_task_config(text, "task.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kFullBlock =
    "robot:\n"
    "  tool_offset: {xyz: [0.01, 0.0, 0.15], rpy: [0.0, 0.0, 1.5707963267948966]}\n"
    "  joint_noise:\n"
    "    shoulder_pan_joint: 1.0e-4\n"
    "    shoulder_lift_joint: 1.0e-4\n"
    "    elbow_joint: 2.0e-4\n"
    "    wrist_1_joint: 0\n"
    "    wrist_2_joint: 1.0e-4\n"
    "    wrist_3_joint: 1.0e-4\n";

TEST(RobotTaskBlock, ReadsToolOffsetAndJointNoise) {
  const Case c(kFullBlock);
  const TaskConfig task = parse_task_config(c.text, "task.yaml");
  ASSERT_TRUE(task.robot.has_value());
  EXPECT_EQ(task.robot->line, c.first_line);
  EXPECT_EQ(task.robot->joint_noise.at("elbow_joint"), 2e-4);
  EXPECT_EQ(task.robot->joint_noise.at("wrist_1_joint"), 0.0);
  EXPECT_EQ(task.line_of("robot.joint_noise.elbow_joint"), c.first_line + 5);
  const Eigen::Isometry3d T = tool_offset_of(*task.robot);
  EXPECT_NEAR((T.translation() - Eigen::Vector3d(0.01, 0, 0.15)).norm(), 0.0, 1e-15);
  // A yaw of 90 deg turns G's x axis onto the tool link's y axis.
  EXPECT_NEAR((T.linear().col(0) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);

  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  const auto stds = joint_noise_of(task, chain);
  ASSERT_TRUE(stds.has_value());
  EXPECT_EQ(stds->size(), 6);
  EXPECT_EQ((*stds)(2), 2e-4);
}

TEST(RobotTaskBlock, PositionAndQuaternionStyle) {
  const Case c(
      "robot:\n  tool_offset:\n    position: [0, 0, 0.1]\n"
      "    quaternion: [0.7071, 0.7071, 0, 0]\n");
  const TaskConfig task = parse_task_config(c.text, "task.yaml");
  const Eigen::Isometry3d T = tool_offset_of(*task.robot);
  // Rotated 90 deg about x (normalised from the typed 0.7071).
  EXPECT_NEAR((T.linear().col(1) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_FALSE(joint_noise_of(task, load_kinematic_chain(test::kUr5, "base_link", "tool0")));
}

TEST(RobotTaskBlock, UnknownKeyGetsTheNearestKey) {
  const Case c("robot:\n  tool_ofset: {xyz: [0, 0, 0]}\n");
  EXPECT_EQ(error_of(c.text), "task.yaml:" + std::to_string(c.first_line + 1) +
                                  ": robot.tool_ofset: unknown key 'tool_ofset'; did you mean "
                                  "'tool_offset'? (allowed: tool_offset, joint_noise)");
}

TEST(RobotTaskBlock, UnknownOffsetKey) {
  const Case c("robot:\n  tool_offset: {xyz: [0, 0, 0], rpi: [0, 0, 0]}\n");
  EXPECT_NE(
      error_of(c.text).find(": robot.tool_offset.rpi: unknown key 'rpi'; did you mean 'rpy'?"),
      std::string::npos);
}

TEST(RobotTaskBlock, BothStylesAtOnce) {
  const Case c("robot:\n  tool_offset: {xyz: [0, 0, 0], quaternion: [1, 0, 0, 0]}\n");
  EXPECT_EQ(error_of(c.text), "task.yaml:" + std::to_string(c.first_line + 1) +
                                  ": robot.tool_offset: give position + quaternion or xyz + rpy, "
                                  "not keys of both");
}

TEST(RobotTaskBlock, WrongNumberOfValues) {
  const Case c("robot:\n  tool_offset:\n    xyz: [0, 0]\n");
  EXPECT_EQ(error_of(c.text), "task.yaml:" + std::to_string(c.first_line + 2) +
                                  ": robot.tool_offset.xyz: expected a list of 3 numbers, got 2");
}

TEST(RobotTaskBlock, NotANumber) {
  const Case c("robot:\n  tool_offset:\n    rpy: [0, zero, 0]\n");
  EXPECT_NE(error_of(c.text).find(": robot.tool_offset.rpy[1]: expected a finite number, got "
                                  "'zero'"),
            std::string::npos)
      << error_of(c.text);
}

TEST(RobotTaskBlock, QuaternionMustBeUnit) {
  const Case c("robot:\n  tool_offset:\n    quaternion: [1, 1, 0, 0]\n");
  EXPECT_EQ(error_of(c.text), "task.yaml:" + std::to_string(c.first_line + 2) +
                                  ": robot.tool_offset.quaternion: a quaternion [w, x, y, z] "
                                  "must have norm 1 (got 1.41421)");
}

TEST(RobotTaskBlock, NegativeNoise) {
  const Case c("robot:\n  joint_noise:\n    elbow_joint: -1e-4\n");
  EXPECT_EQ(error_of(c.text), "task.yaml:" + std::to_string(c.first_line + 2) +
                                  ": robot.joint_noise.elbow_joint: a noise std must be at least 0 "
                                  "(got -0.0001)");
}

TEST(RobotTaskBlock, JointNoiseNotAMapping) {
  const Case c("robot:\n  joint_noise: 1.0e-4\n");
  EXPECT_NE(error_of(c.text).find(": robot.joint_noise: expected a mapping of joint name to noise "
                                  "std"),
            std::string::npos);
}

TEST(RobotTaskBlock, JointNoiseForAJointNotInTheChain) {
  std::string block = kFullBlock;
  block.replace(block.find("elbow_joint"), 11, "elbo_joint");
  const Case c(block);
  const TaskConfig task = parse_task_config(c.text, "task.yaml");
  try {
    joint_noise_of(task, load_kinematic_chain(test::kUr5, "base_link", "tool0"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), c.first_line + 5);
    EXPECT_NE(std::string(e.what()).find(
                  "task.yaml:" + std::to_string(c.first_line + 5) +
                  ": robot.joint_noise.elbo_joint: 'elbo_joint' is not a joint of the chain "
                  "base_link -> tool0 in " +
                  test::kUr5 + "; did you mean 'elbow_joint'?"),
              std::string::npos)
        << e.what();
  }
}

TEST(RobotTaskBlock, JointNoiseMissingAJointOfTheChain) {
  const Case c("robot:\n  joint_noise:\n    elbow_joint: 1.0e-4\n");
  const TaskConfig task = parse_task_config(c.text, "task.yaml");
  try {
    joint_noise_of(task, load_kinematic_chain(test::kUr5, "base_link", "tool0"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "task.yaml:" + std::to_string(c.first_line + 1) +
                  ": robot.joint_noise: no std for joints shoulder_pan_joint, shoulder_lift_joint, "
                  "wrist_1_joint, wrist_2_joint, wrist_3_joint of the chain (give every joint "
                  "one; 0 for a noiseless joint)");
  }
}

}  // namespace
}  // namespace contactid::robot
