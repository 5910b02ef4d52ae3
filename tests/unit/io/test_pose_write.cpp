#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "contactid/io/pose_io.hpp"

namespace contactid::io {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Random poses with awkward values: long mantissas, tiny and huge magnitudes,
// negative zero, quaternions that are unit only up to rounding.
Trajectory random_trajectory(bool with_labels) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> step(1e-4, 0.1);
  Trajectory traj;
  traj.source = "memory";
  double t = -3.0;
  const char* names[] = {"free", "c1, tip", "say \"hi\"", "", " c23 "};
  for (int i = 0; i < 500; ++i) {
    PoseSample s;
    t += step(rng);
    s.t = t;
    s.p = {unit(rng) * 1e-3, unit(rng) * 123.456, unit(rng) * 1e-300};
    if (i == 7) s.p = {-0.0, 0.0, 1e300};
    Eigen::Quaterniond q(unit(rng), unit(rng), unit(rng), unit(rng));
    q.normalize();
    s.q = {q.w(), q.x(), q.y(), q.z()};
    traj.samples.push_back(s);
    if (with_labels) traj.labels.emplace_back(names[i % 5]);
  }
  return traj;
}

void expect_bit_equal(const Trajectory& a, const Trajectory& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const PoseSample& x = a.samples[i];
    const PoseSample& y = b.samples[i];
    ASSERT_EQ(bits(x.t), bits(y.t)) << "sample " << i;
    for (int k = 0; k < 3; ++k) ASSERT_EQ(bits(x.p[k]), bits(y.p[k])) << "sample " << i;
    for (int k = 0; k < 4; ++k) ASSERT_EQ(bits(x.q[k]), bits(y.q[k])) << "sample " << i;
  }
  EXPECT_EQ(a.labels, b.labels);
}

TEST(PoseWrite, RoundTripIsBitExact) {
  for (const bool labels : {false, true}) {
    const Trajectory original = random_trajectory(labels);
    std::ostringstream out;
    write_pose_csv(out, original);
    const Trajectory back = parse_pose_csv(out.str(), "round.csv");
    expect_bit_equal(original, back);
    EXPECT_EQ(back.has_labels(), labels);
    EXPECT_EQ(back.samples[0].line, 2u);
  }
}

TEST(PoseWrite, WritesTheContractHeaderAnd17Digits) {
  Trajectory traj;
  traj.samples.push_back(PoseSample{0.1, {1, 2, 3}, {1, 0, 0, 0}, 0});
  std::ostringstream out;
  write_pose_csv(out, traj);
  EXPECT_EQ(out.str(),
            "t,px,py,pz,qw,qx,qy,qz\n"
            "0.10000000000000001,1,2,3,1,0,0,0\n");
  traj.labels = {"c1"};
  std::ostringstream labelled;
  write_pose_csv(labelled, traj);
  EXPECT_EQ(labelled.str(),
            "t,px,py,pz,qw,qx,qy,qz,label\n"
            "0.10000000000000001,1,2,3,1,0,0,0,c1\n");
}

TEST(PoseWrite, RefusesLabelsItCannotRepresent) {
  Trajectory traj;
  traj.samples.push_back(PoseSample{});
  traj.labels = {"a", "b"};
  std::ostringstream out;
  EXPECT_THROW(write_pose_csv(out, traj), std::invalid_argument);
  traj.labels = {"two\nlines"};
  EXPECT_THROW(write_pose_csv(out, traj), std::invalid_argument);
}

}  // namespace
}  // namespace contactid::io
