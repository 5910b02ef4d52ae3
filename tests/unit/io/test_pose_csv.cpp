#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "contactid/io/pose_io.hpp"

namespace contactid::io {
namespace {

TEST(PoseCsv, ReadsColumnsByNameInAnyOrderAndIgnoresExtras) {
  const std::string text =
      "qz,force,t,px,qw,py,qx,pz,qy\n"
      "0,7.5,0.5,1,1,2,0,3,0\n"
      "0.6,-1,0.75,1.5,0.8,2.5,0,3.5,0\n";
  const Trajectory traj = parse_pose_csv(text, "order.csv");
  EXPECT_EQ(traj.source, "order.csv");
  ASSERT_EQ(traj.size(), 2u);
  EXPECT_FALSE(traj.has_labels());
  const PoseSample& a = traj.samples[0];
  EXPECT_EQ(a.t, 0.5);
  EXPECT_EQ(a.p, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(a.q, (std::array<double, 4>{1, 0, 0, 0}));
  EXPECT_EQ(a.line, 2u);
  const PoseSample& b = traj.samples[1];
  EXPECT_EQ(b.t, 0.75);
  EXPECT_EQ(b.p, (std::array<double, 3>{1.5, 2.5, 3.5}));
  EXPECT_DOUBLE_EQ(b.q[0], 0.8);
  EXPECT_DOUBLE_EQ(b.q[3], 0.6);
  EXPECT_EQ(b.q[1], 0.0);
  EXPECT_EQ(b.line, 3u);
}

TEST(PoseCsv, KeepsQuotedLabelsWithCommasAndQuotes) {
  const std::string text =
      "t,px,py,pz,qw,qx,qy,qz,label\n"
      "0,0,0,0,1,0,0,0,free\n"
      "1,0,0,0,1,0,0,0,\"c1, tip on surface\"\n"
      "2,0,0,0,1,0,0,0,  \"said \"\"go\"\"\"  \n"
      "3,0,0,0,1,0,0,0,\n"
      "4,\"0.25\",0,0,1,0,0,0,\" padded \"\n";
  const Trajectory traj = parse_pose_csv(text, "labels.csv");
  ASSERT_TRUE(traj.has_labels());
  ASSERT_EQ(traj.labels.size(), 5u);
  EXPECT_EQ(traj.labels[0], "free");
  EXPECT_EQ(traj.labels[1], "c1, tip on surface");
  EXPECT_EQ(traj.labels[2], "said \"go\"");
  EXPECT_EQ(traj.labels[3], "");
  EXPECT_EQ(traj.labels[4], " padded ");
  EXPECT_EQ(traj.samples[4].p[0], 0.25);  // quoted numbers are numbers too
}

TEST(PoseCsv, AcceptsCrlfSpacesBlankLinesAndByteOrderMark) {
  const std::string text =
      "\xEF\xBB\xBF t , px,py,pz,qw,qx,qy,qz\r\n"
      "\r\n"
      "  0.1 ,\t+1e-3, 2 ,3,1,0,0,0\r\n"
      "   \r\n"
      "0.2,1,2,3,1,0,0,0\r\n";
  const Trajectory traj = parse_pose_csv(text, "crlf.csv");
  ASSERT_EQ(traj.size(), 2u);
  EXPECT_EQ(traj.samples[0].t, 0.1);
  EXPECT_EQ(traj.samples[0].p[0], 1e-3);
  EXPECT_EQ(traj.samples[0].line, 3u);
  EXPECT_EQ(traj.samples[1].line, 5u);
}

TEST(PoseCsv, LastLineWithoutNewlineIsRead) {
  const Trajectory traj = parse_pose_csv("t,px,py,pz,qw,qx,qy,qz\n5,1,2,3,1,0,0,0", "x.csv");
  ASSERT_EQ(traj.size(), 1u);
  EXPECT_EQ(traj.samples[0].t, 5.0);
}

TEST(PoseCsv, NormalisesSlightlyOffQuaternions) {
  // Norms 1.0005 and 0.9992: within the 1e-3 tolerance, so scaled to unit.
  const std::string text =
      "t,px,py,pz,qw,qx,qy,qz\n"
      "0,0,0,0,1.0005,0,0,0\n"
      "1,0,0,0,0.5,0.5,0.5,0.4992\n";
  const Trajectory traj = parse_pose_csv(text, "norm.csv");
  ASSERT_EQ(traj.size(), 2u);
  EXPECT_EQ(traj.samples[0].q[0], 1.0);
  for (const auto& s : traj.samples) {
    const auto& q = s.q;
    EXPECT_NEAR(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]), 1.0, 1e-15);
  }
  const double norm = std::sqrt(0.75 + 0.4992 * 0.4992);
  EXPECT_NEAR(traj.samples[1].q[3], 0.4992 / norm, 1e-15);
  EXPECT_NEAR(traj.samples[1].q[1], 0.5 / norm, 1e-15);
  EXPECT_GT(traj.samples[1].q[1], 0.5);  // really rescaled, not passed through
}

}  // namespace
}  // namespace contactid::io
