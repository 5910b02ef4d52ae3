// The outlier screening against glitches put into simulated insertions.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <set>

#include "contactid/segment/pose_outliers.hpp"
#include "contactid/sim/simulate.hpp"
#include "noisy_insertion.hpp"

namespace contactid {
namespace {

constexpr double kThreshold = 8.0;

using test::noisy_insertion;

std::vector<std::vector<PoseMatrix>> simulated(const sim::SimConfig& c) {
  return {to_matrices(sim::simulate(c).trajectory)};
}

// Moves `count` distinct random samples by `jump` m in a random direction.
std::set<std::size_t> jump(std::vector<PoseMatrix>& poses, std::size_t count, double jump,
                           unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<std::size_t> pick(0, poses.size() - 1);
  std::normal_distribution<double> gauss;
  std::set<std::size_t> moved;
  while (moved.size() < count) moved.insert(pick(random));
  for (std::size_t i : moved) {
    Eigen::Vector3d d(gauss(random), gauss(random), gauss(random));
    d *= jump / d.norm();
    for (int k = 0; k < 3; ++k) poses[i].position[static_cast<std::size_t>(k)] += d[k];
  }
  return moved;
}

std::set<std::size_t> flagged(const OutlierScreen& screen) {
  std::set<std::size_t> out;
  for (const auto& o : screen.outliers) out.insert(o.sample);
  return out;
}

TEST(PoseOutliers, CleanInsertionsFlagNothing) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
    for (int insertions : {1, 3}) {
      auto poses = simulated(noisy_insertion(seed, insertions));
      const OutlierScreen s = screen_pose_outliers(poses, std::nullopt, kThreshold);
      EXPECT_TRUE(s.outliers.empty())
          << "seed " << seed << ": " << s.outliers.size() << " flagged, first at sample "
          << s.outliers[0].sample << " distance " << s.outliers[0].distance;
    }
}

TEST(PoseOutliers, CleanFastLogsFlagNothing) {
  for (double rate : {200.0, 1000.0}) {
    auto poses = simulated(noisy_insertion(4, 1, rate));
    EXPECT_TRUE(screen_pose_outliers(poses, std::nullopt, kThreshold).outliers.empty()) << rate;
  }
}

TEST(PoseOutliers, FindsEveryFiveMillimetreJumpAndNothingElse) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    auto poses = simulated(noisy_insertion(seed, 3));
    const std::size_t count = poses[0].size() / 100;  // 1%
    const std::set<std::size_t> moved = jump(poses[0], count, 0.005, seed);
    const OutlierScreen s = screen_pose_outliers(poses, std::nullopt, kThreshold);
    EXPECT_EQ(flagged(s), moved) << "seed " << seed;
    for (std::size_t i = 0; i < poses[0].size(); ++i)
      EXPECT_EQ(poses[0][i].excluded, moved.count(i) == 1) << i;
    // The noise is measured without them: still the simulated one.
    EXPECT_NEAR(s.noise.position_std / 5e-5, 1.0, 0.15);
  }
}

TEST(PoseOutliers, FindsSmallJumpsJustAboveTheThreshold) {
  // 1 mm is 20 position stds: well above 8 even after the prediction's noise.
  auto poses = simulated(noisy_insertion(7));
  const std::set<std::size_t> moved = jump(poses[0], 5, 0.001, 7);
  EXPECT_EQ(flagged(screen_pose_outliers(poses, std::nullopt, kThreshold)), moved);
}

TEST(PoseOutliers, FindsBurstsAndTheEnds) {
  auto poses = simulated(noisy_insertion(2));
  auto& p = poses[0];
  const std::size_t n = p.size();
  const std::set<std::size_t> moved = {0, 1, 200, 201, 202, n - 1};
  for (std::size_t i : moved) p[i].position[2] += 0.004;
  EXPECT_EQ(flagged(screen_pose_outliers(poses, std::nullopt, kThreshold)), moved);
}

// Sample 0 is predicted by extrapolation from sample 1 on: a glitch there
// pulls it further than the glitch itself is off, yet only the glitch is one.
TEST(PoseOutliers, AGlitchNextToAnEndFlagsOnlyItself) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    auto poses = simulated(noisy_insertion(seed));
    auto& p = poses[0];
    const std::set<std::size_t> moved = {1, p.size() - 2};
    for (std::size_t i : moved) p[i].position[0] -= 0.005;
    EXPECT_EQ(flagged(screen_pose_outliers(poses, std::nullopt, kThreshold)), moved) << seed;
  }
}

TEST(PoseOutliers, FindsOrientationGlitches) {
  auto poses = simulated(noisy_insertion(3));
  auto& p = poses[0];
  const std::set<std::size_t> turned = {50, 300};
  for (std::size_t i : turned) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(2.0 * sim::kDeg, Eigen::Vector3d::UnitX()) * p[i].R();
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p[i].rotation.data()) = R;
  }
  EXPECT_EQ(flagged(screen_pose_outliers(poses, std::nullopt, kThreshold)), turned);
}

TEST(PoseOutliers, ConfiguredNoiseIsUsed) {
  auto poses = simulated(noisy_insertion(5));
  jump(poses[0], 3, 0.005, 5);
  // A noise model 100x too large sees no 5 mm glitch: 5 mm is 1 of its stds.
  const PoseNoise loose{5e-3, 5.0 * sim::kDeg, 0};
  const OutlierScreen s = screen_pose_outliers(poses, loose, kThreshold);
  EXPECT_TRUE(s.outliers.empty());
  EXPECT_FALSE(s.noise_estimated);
  EXPECT_EQ(s.noise.position_std, 5e-3);
}

// The samples are judged in pieces on several threads and the candidates
// taken in sample order: the same flags, distances and noise to the bit. A
// three-insertion log at 200 Hz with 1% of its samples moved is a dozen
// pieces, and its glitches lie in several of them.
TEST(PoseOutliers, TheSameOnAnyNumberOfThreads) {
  const auto clean = simulated(noisy_insertion(3, 3, 200.0));
  auto glitched = clean;
  const std::set<std::size_t> moved = jump(glitched[0], glitched[0].size() / 100, 0.005, 3);
  auto one_poses = glitched;
  const OutlierScreen one = screen_pose_outliers(one_poses, std::nullopt, kThreshold, 1);
  ASSERT_EQ(flagged(one), moved);
  for (unsigned threads : {2u, 3u}) {
    auto poses = glitched;
    const OutlierScreen many = screen_pose_outliers(poses, std::nullopt, kThreshold, threads);
    ASSERT_EQ(many.outliers.size(), one.outliers.size()) << threads << " threads";
    for (std::size_t k = 0; k < one.outliers.size(); ++k) {
      EXPECT_EQ(many.outliers[k].sample, one.outliers[k].sample) << threads << " threads";
      EXPECT_EQ(many.outliers[k].distance, one.outliers[k].distance) << threads << " threads";
    }
    EXPECT_EQ(many.noise.position_std, one.noise.position_std) << threads << " threads";
    EXPECT_EQ(many.noise.orientation_std, one.noise.orientation_std) << threads << " threads";
    for (std::size_t i = 0; i < poses[0].size(); ++i)
      ASSERT_EQ(poses[0][i].excluded, one_poses[0][i].excluded) << i << ", " << threads;
  }
}

TEST(PoseOutliers, ThresholdZeroAndExactDataFlagNothing) {
  auto poses = simulated(noisy_insertion(6));
  jump(poses[0], 3, 0.005, 6);
  EXPECT_TRUE(screen_pose_outliers(poses, std::nullopt, 0.0).outliers.empty());
  sim::SimConfig exact = noisy_insertion(6);
  exact.position_noise = exact.orientation_noise = 0.0;
  auto clean = simulated(exact);
  const OutlierScreen s = screen_pose_outliers(clean, PoseNoise{0.0, 0.0, 0}, kThreshold);
  EXPECT_TRUE(s.outliers.empty());
}

}  // namespace
}  // namespace contactid
