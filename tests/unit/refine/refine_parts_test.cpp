// The parts the refinement's weighting stands on: the pose predicted from a
// sample's neighbours (independent of the sample's own noise), and the rows'
// second-order shift under orientation noise, against a Monte Carlo mean.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "contactid/segment/state_rows.hpp"
#include "neighbour_pose.hpp"
#include "peg_support.hpp"

namespace contactid::test {
namespace {

PoseMatrix pose_at(double t, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  PoseMatrix m;
  m.t = t;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.rotation.data()) = R;
  Eigen::Map<Eigen::Vector3d>(m.position.data()) = p;
  return m;
}

// Position a cubic in t; orientation a rotation at constant rate about a
// fixed axis (its rotation vector relative to any sample is linear in t).
std::vector<PoseMatrix> smooth_motion(std::size_t n) {
  std::vector<PoseMatrix> out;
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.02 * static_cast<double>(i);
    const Eigen::Vector3d p(0.3 + 0.1 * t - 0.2 * t * t + 0.05 * t * t * t, 0.05 - 0.3 * t,
                            0.1 + 0.02 * t * t);
    out.push_back(pose_at(t, Eigen::AngleAxisd(0.2 + 0.4 * t, axis).toRotationMatrix(), p));
  }
  return out;
}

TEST(NeighbourPose, ReproducesASmoothMotionFromTheNeighboursAlone) {
  std::vector<PoseMatrix> poses = smooth_motion(40);
  const PoseMatrix truth = poses[20];
  // The sample itself is far off: a prediction that used it would show it.
  poses[20].position[0] += 0.01;
  poses[20].rotation[1] += 0.01;
  const PoseMatrix predicted = refinement::neighbour_pose(poses, 20);
  EXPECT_EQ(predicted.t, truth.t);
  EXPECT_LT((predicted.p() - truth.p()).norm(), 1e-12);
  EXPECT_LT((predicted.R() - truth.R()).norm(), 1e-12);
}

TEST(NeighbourPose, SkipsExcludedSamplesAndUsesOneSideAtTheEnds) {
  std::vector<PoseMatrix> poses = smooth_motion(40);
  poses[19].excluded = true;
  poses[19].position[2] += 1.0;
  EXPECT_LT((refinement::neighbour_pose(poses, 20).p() - poses[20].p()).norm(), 1e-11);
  // The first sample: 4 after it only, fewer than 5 neighbours, so its own pose.
  poses[0].position[1] += 0.5;
  EXPECT_EQ(refinement::neighbour_pose(poses, 0).p(), poses[0].p());
  // The third: 2 before, 4 after.
  const std::vector<PoseMatrix> clean = smooth_motion(40);
  EXPECT_LT((refinement::neighbour_pose(clean, 2).p() - clean[2].p()).norm(), 1e-11);
}

// Antithetic pairs (+delta, -delta) cancel the first-order term exactly, so the Monte
// Carlo error of the mean shift is of the order of the shift over sqrt(pairs).
// The noise is F z, z standard normal (6: position, then world-frame
// rotation vector).
void expect_shift_matches_monte_carlo(const StateModel& state, const PoseMatrix& pose,
                                      const Eigen::Matrix<double, 6, 6>& F) {
  SCOPED_TRACE(state.name);
  constexpr int kPairs = 20000;
  const RowNoiseShift shift = pose_noise_shift(state, pose, F);
  ASSERT_TRUE(shift.valid);
  const StateRows base = state_rows(state, std::span<const PoseMatrix>(&pose, 1));
  Eigen::MatrixXd mean_A = Eigen::MatrixXd::Zero(base.A.rows(), base.A.cols());
  Eigen::VectorXd mean_b = Eigen::VectorXd::Zero(base.b.size());
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < kPairs; ++k) {
    Eigen::Matrix<double, 6, 1> z;
    for (int a = 0; a < 6; ++a) z(a) = normal(rng);
    const Eigen::Matrix<double, 6, 1> delta = F * z;
    const Eigen::Vector3d w = delta.tail<3>();
    for (double sign : {1.0, -1.0}) {
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(w.norm(), sign * w.normalized()).toRotationMatrix() * pose.R();
      const PoseMatrix moved = pose_at(pose.t, R, pose.p() + sign * delta.head<3>());
      const StateRows rows = state_rows(state, std::span<const PoseMatrix>(&moved, 1));
      ASSERT_EQ(rows.A.rows(), base.A.rows());
      mean_A += rows.A - base.A;
      mean_b += rows.b - base.b;
    }
  }
  mean_A /= 2.0 * kPairs;
  mean_b /= 2.0 * kPairs;
  const double scale = shift.A.norm() + shift.b.norm();
  ASSERT_GT(scale, 0.0);
  EXPECT_LT((mean_A - shift.A).norm() + (mean_b - shift.b).norm(), 0.03 * scale);
}

TEST(PoseNoiseShift, IsTheMonteCarloMeanOfTheRowsUnderTheNoise) {
  // A peg tilted 3 deg (the end of an uprighting), where the lowest rim
  // point turns fastest with the orientation.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-3.0 * sim::kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(3.141592653589793, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const PoseMatrix pose = pose_at(0.0, R, Eigen::Vector3d(0.3, 0.05, 0.15));
  // Isotropic and independent: 0.5 mm, 0.003 rad, well inside the
  // second-order regime.
  Eigen::Matrix<double, 6, 1> stds;
  stds << 5e-4, 5e-4, 5e-4, 3e-3, 3e-3, 3e-3;
  const Eigen::Matrix<double, 6, 6> isotropic = stds.asDiagonal();
  // Correlated, as encoder noise through an arm: a random factor of the same size.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, 6, 6> correlated;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) correlated(i, j) = stds(i) * normal(rng) / std::sqrt(6.0);
  for (const Eigen::Matrix<double, 6, 6>* F :
       {&isotropic, static_cast<const Eigen::Matrix<double, 6, 6>*>(&correlated)}) {
    expect_shift_matches_monte_carlo(c1_tangent(), pose, *F);
    expect_shift_matches_monte_carlo(c2_tangent(), pose, *F);
    expect_shift_matches_monte_carlo(c23_tangent(), pose, *F);
  }
}

}  // namespace
}  // namespace contactid::test
