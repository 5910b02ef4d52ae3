// The joint-log reader's rules (joint_log.hpp), each with its message, and the
// joint-limit warning (joint_limits.hpp).
#include "contactid/robot/joint_log.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "contactid/errors.hpp"
#include "contactid/robot/joint_limits.hpp"
#include "contactid/robot/joint_trajectory.hpp"
#include "robot_test_support.hpp"

namespace contactid::robot {
namespace {

const std::vector<std::string> kJoints = {"j1", "j2"};

std::string error_of(const std::string& text) {
  try {
    parse_joint_csv(text, "log.csv", kJoints);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RobotJointLog, ColumnsByNameExtraIgnoredLabelKept) {
  const JointLog log = parse_joint_csv(
      "\xEF\xBB\xBFj2, other ,t,label,j1\r\n0.5,x,0,free,0.25\r\n\r\n0.75,y,0.02,\"c1, "
      "a\",1e-3\r\n",
      "log.csv", kJoints);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log.t[1], 0.02);
  EXPECT_EQ(log.q(0, 0), 0.25);
  EXPECT_EQ(log.q(0, 1), 0.5);
  EXPECT_EQ(log.q(1, 0), 1e-3);
  EXPECT_EQ(log.labels, (std::vector<std::string>{"free", "c1, a"}));
  EXPECT_EQ(log.lines, (std::vector<std::size_t>{2, 4}));
}

TEST(RobotJointLog, MissingJointColumnNamesItAndTheNearMiss) {
  EXPECT_EQ(error_of("t,j1,jj2\n0,1,2\n"),
            "log.csv:1: missing column 'j2'; a joint log needs t and one column per joint of the "
            "chain, named as in the URDF: j1, j2 (columns found: t, j1, jj2); column 'jj2' may be "
            "'j2'?");
}

TEST(RobotJointLog, MissingTime) {
  EXPECT_NE(error_of("time,j1,j2\n0,1,2\n").find("log.csv:1: missing column 't'"),
            std::string::npos);
}

TEST(RobotJointLog, NonFiniteValue) {
  EXPECT_EQ(error_of("t,j1,j2\n0,1,2\n0.1,nan,2\n"), "log.csv:3: column 'j1': nan is not finite");
  EXPECT_EQ(error_of("t,j1,j2\n0,1,inf\n"), "log.csv:2: column 'j2': inf is not finite");
}

TEST(RobotJointLog, NotANumber) {
  EXPECT_EQ(error_of("t,j1,j2\n0,1,2\n0.1,1.5rad,2\n"),
            "log.csv:3: column 'j1': '1.5rad' is not a number");
}

TEST(RobotJointLog, TimeMustIncrease) {
  EXPECT_EQ(error_of("t,j1,j2\n0,1,2\n0.1,1,2\n0.1,1,2\n"),
            "log.csv:4: t = 0.1 is not after the previous sample's t = 0.1 (line 3); time must "
            "increase strictly");
  EXPECT_NE(error_of("t,j1,j2\n0.2,1,2\n0.1,1,2\n").find("log.csv:3: t = 0.1"), std::string::npos);
}

TEST(RobotJointLog, RowLengthMustMatchTheHeader) {
  EXPECT_EQ(error_of("t,j1,j2\n0,1\n"),
            "log.csv:2: row has 2 fields but the header (line 1) has 3");
}

TEST(RobotJointLog, DuplicateColumn) {
  EXPECT_EQ(error_of("t,j1,j2,j1\n0,1,2,3\n"),
            "log.csv:1: duplicate column name 'j1' (columns 2 and 4)");
}

TEST(RobotJointLog, EmptyAndHeaderOnly) {
  EXPECT_EQ(error_of(""), "log.csv: no joint samples (empty file)");
  EXPECT_EQ(error_of("t,j1,j2\n"), "log.csv:1: no joint samples after the header");
}

TEST(RobotJointLog, WriteThenReadGivesTheSameDoubles) {
  JointLog log;
  log.source = "x";
  log.joint_names = kJoints;
  log.t = {0.0, 1.0 / 3.0};
  log.q.resize(2, 2);
  log.q << 0.1, -2.0 / 7.0, 1e-17, 3.141592653589793;
  log.labels = {"a\"b", "c,d"};
  log.lines = {2, 3};
  std::ostringstream out;
  write_joint_csv(out, log);
  const JointLog back = parse_joint_csv(out.str(), "x", kJoints);
  EXPECT_EQ(back.t, log.t);
  EXPECT_EQ(back.q, log.q);
  EXPECT_EQ(back.labels, log.labels);
}

TEST(RobotJointLog, LooksLikeAJointLog) {
  const auto dir = test::robot_test_dir();
  EXPECT_TRUE(looks_like_joint_log(test::write_file(dir / "j.csv", "t,j1,label\n0,1,free\n")));
  EXPECT_FALSE(looks_like_joint_log(
      test::write_file(dir / "p.csv", "t,px,py,pz,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n")));
  EXPECT_FALSE(looks_like_joint_log(test::write_file(dir / "p.tum", "0 0 0 0 0 0 0 1\n")));
  EXPECT_FALSE(looks_like_joint_log(dir / "absent.csv"));
}

TEST(RobotJointLimits, ExceedingALimitWarnsWithTheLineAndTheWorstValue) {
  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  std::string text = "t";
  for (const auto& j : test::kUr5Joints) text += "," + j;
  text += "\n0,0,0,0,0,0,0\n0.1,0,0,6.3,0,0,0\n0.2,0,0,7.0,0,0,0\n0.3,0,0,0,-6.5,0,0\n";
  const JointLog log = parse_joint_csv(text, "arm.csv", chain.joint_names());
  const auto warnings = joint_limit_warnings(chain, log);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0].rfind("arm.csv:3: joint 'elbow_joint' = 6.3 is above its upper limit "
                              "6.28319 (" +
                                  test::kUr5 + " line ",
                              0),
            0u)
      << warnings[0];
  EXPECT_NE(warnings[0].find("2 of 4 samples are outside [-6.28319, 6.28319], the worst by "
                             "0.716815 (at line 4)"),
            std::string::npos)
      << warnings[0];
  EXPECT_EQ(
      warnings[1].rfind("arm.csv:5: joint 'wrist_1_joint' = -6.5 is below its lower limit", 0), 0u)
      << warnings[1];
  // A warning, not an error: the poses are still computed.
  EXPECT_EQ(to_trajectory(chain, log).size(), 4u);
}

TEST(RobotJointLimits, WithinTheLimitsNoWarning) {
  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  std::string text = "t";
  for (const auto& j : test::kUr5Joints) text += "," + j;
  text += "\n0,6.28,-6.28,0,0,0,0\n";
  EXPECT_TRUE(
      joint_limit_warnings(chain, parse_joint_csv(text, "a.csv", chain.joint_names())).empty());
}

}  // namespace
}  // namespace contactid::robot
