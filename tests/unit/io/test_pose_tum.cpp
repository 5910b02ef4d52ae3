#include <gtest/gtest.h>

#include <string>

#include "contactid/io/pose_io.hpp"

namespace contactid::io {
namespace {

TEST(PoseTum, MatchesTheSameDataInCsvWithWLast) {
  const std::string tum =
      "# timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "1.5 0.1 -0.2 0.3 0.1 0.2 0.3 0.92736184954957\n"
      "   # an indented comment\n"
      "1.52\t0.11  -0.21 0.31 0 0 0.6 0.8\r\n"
      "1.54 0.12 -0.22 0.32 -0.5 0.5 -0.5 0.5\n";
  const std::string csv =
      "t,px,py,pz,qw,qx,qy,qz\n"
      "1.5,0.1,-0.2,0.3,0.92736184954957,0.1,0.2,0.3\n"
      "1.52,0.11,-0.21,0.31,0.8,0,0,0.6\n"
      "1.54,0.12,-0.22,0.32,0.5,-0.5,0.5,-0.5\n";
  const Trajectory a = parse_pose_tum(tum, "poses.tum");
  const Trajectory b = parse_pose_csv(csv, "poses.csv");
  EXPECT_EQ(a.source, "poses.tum");
  EXPECT_FALSE(a.has_labels());
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.samples[i].t, b.samples[i].t);
    EXPECT_EQ(a.samples[i].p, b.samples[i].p);
    EXPECT_EQ(a.samples[i].q, b.samples[i].q) << "sample " << i;
  }
  EXPECT_EQ(a.samples[1].q[0], 0.8);  // w came from the last field
  EXPECT_EQ(a.samples[1].q[3], 0.6);
  EXPECT_EQ(a.samples[0].line, 3u);
  EXPECT_EQ(a.samples[1].line, 5u);
  EXPECT_EQ(a.samples[2].line, 6u);
}

TEST(PoseTum, NormalisesSlightlyOffQuaternions) {
  const Trajectory traj = parse_pose_tum("0 0 0 0 0 0 0 0.9995\n", "n.tum");
  ASSERT_EQ(traj.size(), 1u);
  EXPECT_EQ(traj.samples[0].q, (std::array<double, 4>{1, 0, 0, 0}));
}

}  // namespace
}  // namespace contactid::io
