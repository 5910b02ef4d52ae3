// The command lines of joint input: usage errors (exit 2), bad URDF (exit 4),
// bad joint log (exit 3), each with its message; the simulator's pose outputs
// unchanged by --joint-output.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "robot_cli_support.hpp"

namespace contactid::test {
namespace {

std::string joint_log(const std::filesystem::path& dir) {
  std::string text = "t";
  for (const auto& j : kUr5Joints) text += "," + j;
  return write_file(dir / "joints.csv", text + "\n0,0,-1.2,1.6,-1.97,-1.57,0\n");
}

TEST(RobotCli, RobotWithoutBaseAndToolIsAUsageError) {
  const auto dir = robot_test_dir();
  const AppRun r =
      estimate("--task " + kExamples + "/peg_in_hole/task.yaml --input " + joint_log(dir) +
                   " --output " + (dir / "R.json").string() + " --robot " + kUr5,
               dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--robot needs --base LINK and --tool LINK"), std::string::npos)
      << r.output;
}

TEST(RobotCli, BaseWithoutRobotIsAUsageError) {
  const auto dir = robot_test_dir();
  const AppRun r =
      estimate("--task " + kExamples + "/peg_in_hole/task.yaml --input " + joint_log(dir) +
                   " --output " + (dir / "R.json").string() + " --base base_link --tool tool0",
               dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--base and --tool need --robot ROBOT.urdf"), std::string::npos)
      << r.output;
}

TEST(RobotCli, JointLogWithoutRobotIsAUsageError) {
  const auto dir = robot_test_dir();
  const std::string log = joint_log(dir);
  const AppRun r = estimate("--task " + kExamples + "/peg_in_hole/task.yaml --input " + log +
                                " --output " + (dir / "R.json").string(),
                            dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("'" + log +
                          "' has a t column but no pose columns (px ... qz): if it is "
                          "a joint log, give --robot ROBOT.urdf --base LINK --tool LINK"),
            std::string::npos)
      << r.output;
}

TEST(RobotCli, UnknownLinkIsABadConfig) {
  const auto dir = robot_test_dir();
  const AppRun r = estimate("--task " + kExamples + "/peg_in_hole/task.yaml --input " +
                                joint_log(dir) + " --output " + (dir / "R.json").string() +
                                " --robot " + kUr5 + " --base base_link --tool flange",
                            dir);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find(kUr5 + ": tool link 'flange' is not in the URDF"), std::string::npos)
      << r.output;
}

TEST(RobotCli, MissingJointColumnIsBadInput) {
  const auto dir = robot_test_dir();
  const std::string log =
      write_file(dir / "short.csv", "t,shoulder_pan_joint,label\n0,0,free\n0.02,0,free\n");
  const AppRun r = estimate("--task " + kExamples + "/peg_in_hole/task.yaml --input " + log +
                                " --output " + (dir / "R.json").string() + " " + kArm,
                            dir);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find(log + ":1: missing columns 'shoulder_lift_joint', 'elbow_joint'"),
            std::string::npos)
      << r.output;
}

TEST(RobotCli, JointNoiseForAnUnknownJointIsABadConfig) {
  const auto dir = robot_test_dir();
  const std::string task = task_with_robot(dir, "robot:\n  joint_noise: {elbow: 1.0e-4}\n");
  const AppRun r = estimate("--task " + task + " --input " + joint_log(dir) + " --output " +
                                (dir / "R.json").string() + " " + kArm,
                            dir);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("robot.joint_noise.elbow: 'elbow' is not a joint of the chain"),
            std::string::npos)
      << r.output;
}

TEST(RobotCli, SimulatorJointOptionsNeedJointOutput) {
  const auto dir = robot_test_dir();
  const AppRun r = simulate(
      "--output " + (dir / "p.csv").string() + " --truth " + (dir / "t.json").string() + " " + kArm,
      dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("go with --joint-output JOINTS.csv"), std::string::npos) << r.output;
  const AppRun r2 =
      simulate("--output " + (dir / "p.csv").string() + " --truth " + (dir / "t.json").string() +
                   " --joint-output " + (dir / "j.csv").string() + " --robot " + kUr5,
               dir);
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find("--joint-output needs --robot ROBOT.urdf --base LINK --tool LINK"),
            std::string::npos)
      << r2.output;
}

TEST(RobotCli, SimulatorOutOfReachSaysSo) {
  const auto dir = robot_test_dir();
  const AppRun r = simulate("--output " + (dir / "p.csv").string() + " --truth " +
                                (dir / "t.json").string() + " --joint-output " +
                                (dir / "j.csv").string() + " " + kArm + " --hole-center-x 2.0",
                            dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("out of reach"), std::string::npos) << r.output;
}

TEST(RobotCli, SimulatorPoseOutputsDoNotChangeWithTheJointLog) {
  const auto dir = robot_test_dir();
  const std::string common = " --position-noise 5e-5 --orientation-noise-deg 0.05 --seed 3";
  ASSERT_EQ(simulate("--output " + (dir / "a.csv").string() + " --truth " +
                         (dir / "a.json").string() + common,
                     dir)
                .code,
            0);
  const AppRun r =
      simulate("--output " + (dir / "b.csv").string() + " --truth " + (dir / "b.json").string() +
                   common + " --joint-output " + (dir / "j.csv").string() + " " + kArm + kSimTool +
                   kIkSeed + " --joint-noise 1e-4",
               dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(read_all(dir / "a.csv"), read_all(dir / "b.csv"));
  EXPECT_EQ(read_all(dir / "a.json"), read_all(dir / "b.json"));
  EXPECT_EQ(read_all(dir / "j.csv")
                .rfind("t,shoulder_pan_joint,shoulder_lift_joint,elbow_joint,"
                       "wrist_1_joint,wrist_2_joint,wrist_3_joint,label\n",
                       0),
            0u);
}

TEST(RobotCli, ShippedExampleRunsAndUsesThePropagatedNoise) {
  const auto dir = robot_test_dir();
  const std::string ex = kExamples + "/robot";
  const std::string common = " --input " + ex + "/insertion_joints.csv --robot " + ex +
                             "/ur5_like.urdf --base base_link --tool tool0 --truth " + ex +
                             "/truth.json";
  const AppRun r =
      estimate("--task " + ex + "/task.yaml --output " + (dir / "R.json").string() + common, dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("joint noise propagated to the pose: 4.149"), std::string::npos)
      << r.output;
  std::ifstream in(dir / "R.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["robot"]["joint_noise"]["used_by_pipeline"].get<bool>());
  EXPECT_EQ(j["robot"]["joints"].size(), 6u);
  const auto truth = nlohmann::json::parse(std::ifstream(ex + "/truth.json"));
  for (const auto& [name, value] : truth["parameters"].items()) {
    const auto& p = j["parameters"][name];
    EXPECT_LT(std::abs(p["value"].get<double>() - value.get<double>()),
              3.0 * p["std"].get<double>())
        << name;
  }

  // A noise: block is the user's word on the poses: it wins.
  const std::string task =
      write_file(dir / "task.yaml", read_all(ex + "/task.yaml") +
                                        "noise: {position_std: 5.0e-5, orientation_std: 8.7e-4}\n");
  const AppRun r2 =
      estimate("--task " + task + " --output " + (dir / "R2.json").string() + common, dir);
  ASSERT_EQ(r2.code, 0) << r2.output;
  EXPECT_NE(r2.output.find("the task's noise: block is used instead"), std::string::npos)
      << r2.output;
  std::ifstream in2(dir / "R2.json");
  EXPECT_FALSE(nlohmann::json::parse(in2)["robot"]["joint_noise"]["used_by_pipeline"].get<bool>());
}

TEST(RobotCli, RobotBlockWithPoseInputIsIgnoredWithAWarning) {
  const auto dir = robot_test_dir();
  const std::string task = task_with_robot(dir, robot_block(1e-4));
  const AppRun r =
      estimate("--task " + task + " --input " + kExamples +
                   "/peg_in_hole/insertion.csv --use-labels --output " + (dir / "R.json").string(),
               dir);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("the robot: block is ignored: the inputs are poses (no --robot)"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace contactid::test
