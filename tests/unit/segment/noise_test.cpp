// The pose-noise estimate against the simulator's known noise.
#include <gtest/gtest.h>

#include "contactid/segment/pose_noise.hpp"
#include "contactid/sim/simulate.hpp"

namespace contactid {
namespace {

PoseNoise estimate(double position, double orientation, std::uint64_t seed, double rate = 50.0) {
  sim::SimConfig c;
  c.position_noise = position;
  c.orientation_noise = orientation;
  c.seed = seed;
  c.rate = rate;
  const auto poses = to_matrices(sim::simulate(c).trajectory);
  return estimate_pose_noise(std::vector<std::vector<PoseMatrix>>{poses});
}

TEST(PoseNoise, RecoversTheSimulatedNoise) {
  // 501 samples x 3 axes: the robust scale has a relative std of about 3.5%.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PoseNoise n = estimate(5e-5, 0.05 * sim::kDeg, seed);
    EXPECT_NEAR(n.position_std / 5e-5, 1.0, 0.12) << seed;
    EXPECT_NEAR(n.orientation_std / (0.05 * sim::kDeg), 1.0, 0.12) << seed;
  }
}

TEST(PoseNoise, SeparatesPositionFromOrientation) {
  const PoseNoise n = estimate(2e-5, 0.1 * sim::kDeg, 3, 200.0);
  EXPECT_NEAR(n.position_std / 2e-5, 1.0, 0.12);
  EXPECT_NEAR(n.orientation_std / (0.1 * sim::kDeg), 1.0, 0.12);
}

TEST(PoseNoise, ExactPosesGiveAlmostNothing) {
  const PoseNoise n = estimate(0.0, 0.0, 1);
  EXPECT_LT(n.position_std, 1e-6);  // the cubic's own misfit of the motion
  EXPECT_LT(n.orientation_std, 1e-5);
}

// The samples are predicted in pieces on several threads; the errors are
// gathered in sample order, so the estimate is the same to the bit. A 1 kHz
// insertion (10,001 samples, some excluded) is some twenty pieces.
TEST(PoseNoise, TheSameOnAnyNumberOfThreads) {
  sim::SimConfig c;
  c.position_noise = 5e-5;
  c.orientation_noise = 0.05 * sim::kDeg;
  c.rate = 1000.0;
  std::vector<std::vector<PoseMatrix>> inputs{to_matrices(sim::simulate(c).trajectory)};
  c.rate = 50.0;
  inputs.push_back(to_matrices(sim::simulate(c).trajectory));
  for (std::size_t i = 0; i < inputs[0].size(); i += 97) inputs[0][i].excluded = true;
  const PoseNoise one = estimate_pose_noise(inputs, 1);
  ASSERT_GT(one.samples, 10000u);
  for (unsigned threads : {2u, 3u, 0u}) {
    const PoseNoise many = estimate_pose_noise(inputs, threads);
    EXPECT_EQ(many.position_std, one.position_std) << threads << " threads";
    EXPECT_EQ(many.orientation_std, one.orientation_std) << threads << " threads";
    EXPECT_EQ(many.samples, one.samples) << threads << " threads";
  }
}

TEST(PoseNoise, TooShortInputsGiveNoEstimate) {
  std::vector<PoseMatrix> few(8);
  for (std::size_t i = 0; i < few.size(); ++i) few[i].t = static_cast<double>(i);
  EXPECT_EQ(estimate_pose_noise(std::vector<std::vector<PoseMatrix>>{few}).samples, 0u);
}

}  // namespace
}  // namespace contactid
