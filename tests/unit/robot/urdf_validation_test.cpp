// Each URDF validation rule of load_kinematic_chain, with its message.
#include <gtest/gtest.h>

#include "contactid/errors.hpp"
#include "contactid/robot/kinematic_chain.hpp"
#include "robot_test_support.hpp"

namespace contactid::robot {
namespace {

struct Refusal {
  std::string file;
  std::size_t line = 0;
  std::string what;
};

Refusal refusal(const std::string& urdf, const std::string& base, const std::string& tool) {
  try {
    load_kinematic_chain(urdf, base, tool);
  } catch (const ConfigError& e) {
    return {e.file(), e.line(), e.what()};
  }
  ADD_FAILURE() << "no ConfigError for " << urdf << " " << base << " -> " << tool;
  return {};
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  const bool limited = type == "revolute" || type == "prismatic";
  return "  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"" + child + "\"/>\n    <origin xyz=\"0 0 0.1\"/>\n" +
         (type == "fixed" || type == "floating" ? "" : "    <axis xyz=\"0 0 1\"/>\n") +
         (limited ? "    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n" : "") +
         extra + "  </joint>\n";
}

std::string robot(const std::vector<std::string>& links, const std::string& joints) {
  std::string text = "<?xml version=\"1.0\"?>\n<robot name=\"case\">\n";
  for (const auto& l : links) text += "  <link name=\"" + l + "\"/>\n";
  return text + joints + "</robot>\n";
}

TEST(RobotUrdfValidation, UnknownBaseLinkListsTheLinks) {
  const Refusal r = refusal(test::kUr5, "world", "tool0");
  EXPECT_EQ(r.file, test::kUr5);
  EXPECT_NE(r.what.find("base link 'world' is not in the URDF (links: base_link, forearm_link"),
            std::string::npos)
      << r.what;
}

TEST(RobotUrdfValidation, UnknownToolLink) {
  const Refusal r = refusal(test::kUr5, "base_link", "tool1");
  EXPECT_NE(r.what.find(test::kUr5 + ": tool link 'tool1' is not in the URDF"), std::string::npos)
      << r.what;
}

TEST(RobotUrdfValidation, ToolAboveBaseIsRefused) {
  const Refusal r = refusal(test::kUr5, "tool0", "base_link");
  EXPECT_NE(r.what.find("no chain from base 'tool0' down to tool 'base_link': 'tool0' is not an "
                        "ancestor of 'base_link'"),
            std::string::npos)
      << r.what;
}

TEST(RobotUrdfValidation, LinksInTwoBranchesDoNotMakeAChain) {
  const auto dir = test::robot_test_dir();
  const std::string urdf = test::write_file(
      dir / "two_arms.urdf",
      robot({"torso", "left", "right"}, joint("left_j", "revolute", "torso", "left") +
                                            joint("right_j", "revolute", "torso", "right")));
  const Refusal r = refusal(urdf, "left", "right");
  EXPECT_NE(r.what.find("'left' is not an ancestor of 'right' (from the tool up: right -> torso)"),
            std::string::npos)
      << r.what;
}

TEST(RobotUrdfValidation, FloatingJointInTheChainNamesItsLine) {
  const auto dir = test::robot_test_dir();
  const std::string text =
      robot({"world", "body", "tip"},
            joint("free_j", "floating", "world", "body") + joint("j1", "revolute", "body", "tip"));
  const std::string urdf = test::write_file(dir / "floating.urdf", text);
  const Refusal r = refusal(urdf, "world", "tip");
  EXPECT_EQ(r.line, 6u);  // <joint name="free_j" ...> is line 6
  EXPECT_NE(r.what.find(urdf + ":6: joint 'free_j' of the chain is floating"), std::string::npos)
      << r.what;
}

TEST(RobotUrdfValidation, MimicJointInTheChain) {
  const auto dir = test::robot_test_dir();
  const std::string urdf = test::write_file(
      dir / "mimic.urdf",
      robot({"a", "b", "c"}, joint("j1", "revolute", "a", "b") +
                                 joint("j2", "revolute", "b", "c", "    <mimic joint=\"j1\"/>\n")));
  const Refusal r = refusal(urdf, "a", "c");
  EXPECT_NE(r.what.find("joint 'j2' of the chain mimics 'j1'"), std::string::npos) << r.what;
}

TEST(RobotUrdfValidation, OnlyFixedJointsMoveNothing) {
  const Refusal r = refusal(test::kUr5, "wrist_3_link", "tool0");
  EXPECT_NE(r.what.find("has only fixed joints"), std::string::npos) << r.what;
}

TEST(RobotUrdfValidation, SameLinkTwice) {
  const Refusal r = refusal(test::kUr5, "tool0", "tool0");
  EXPECT_NE(r.what.find("base and tool are the same link 'tool0'"), std::string::npos) << r.what;
}

TEST(RobotUrdfValidation, NotAUrdfKeepsTheParsersReason) {
  const auto dir = test::robot_test_dir();
  const std::string urdf =
      test::write_file(dir / "broken.urdf", "<robot name=\"x\"><link></robot>");
  const Refusal r = refusal(urdf, "a", "b");
  EXPECT_NE(r.what.find(urdf + ": not a valid URDF: "), std::string::npos) << r.what;
}

TEST(RobotUrdfValidation, MissingFile) {
  const Refusal r = refusal("/nonexistent/arm.urdf", "a", "b");
  EXPECT_EQ(r.what, "/nonexistent/arm.urdf: cannot open the URDF file");
}

TEST(RobotUrdfValidation, ChainOfTheExampleHasItsJointsAndLimits) {
  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  ASSERT_EQ(chain.dof(), 6u);
  EXPECT_TRUE(chain.joints()[2].has_limits);
  EXPECT_DOUBLE_EQ(chain.joints()[2].upper, 6.283185307179586);
  EXPECT_GT(chain.joints()[2].line, 0u);
  // A sub-chain: the wrist alone.
  const KinematicChain wrist = load_kinematic_chain(test::kUr5, "forearm_link", "tool0");
  EXPECT_EQ(wrist.joint_names(),
            (std::vector<std::string>{"wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
}

}  // namespace
}  // namespace contactid::robot
