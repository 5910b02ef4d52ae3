// Joint noise to pose noise (joint_noise.hpp): the first-order covariance
// J diag(sigma^2) J^T against a Monte Carlo of the forward kinematics, and the
// isotropic reduction against its definition.
#include <gtest/gtest.h>

#include <random>

#include "contactid/robot/joint_noise.hpp"
#include "robot_test_support.hpp"

namespace contactid::robot {
namespace {

TEST(RobotNoisePropagation, CovarianceMatchesMonteCarlo) {
  KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.translation() = Eigen::Vector3d(0, 0, 0.1);
  chain.set_tool_offset(offset);
  Eigen::VectorXd q(6), sigma(6);
  q << 0.2, -1.2, 1.6, -1.9, -1.57, 0.3;
  sigma << 1e-4, 2e-4, 1e-4, 3e-4, 1e-4, 2e-4;
  const PoseCovariance S = pose_covariance(chain, q, sigma);
  const Eigen::Isometry3d T = chain.forward(q);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  constexpr int kDraws = 20000;
  PoseCovariance mc = PoseCovariance::Zero();
  for (int k = 0; k < kDraws; ++k) {
    Eigen::VectorXd dq(6);
    for (int j = 0; j < 6; ++j) dq(j) = sigma(j) * n01(rng);
    const Eigen::Isometry3d Tn = chain.forward(q + dq);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = Tn.translation() - T.translation();
    const Eigen::AngleAxisd d(Tn.linear() * T.linear().transpose());
    e.tail<3>() = d.angle() * d.axis();
    mc += e * e.transpose() / kDraws;
  }
  // Each entry within 5 Monte Carlo standard errors (~sqrt(2/N) of the scale).
  const Eigen::VectorXd scale = S.diagonal().cwiseSqrt();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c)
      EXPECT_NEAR(mc(r, c), S(r, c), 5.0 * std::sqrt(2.0 / kDraws) * scale(r) * scale(c))
          << r << "," << c;
}

TEST(RobotNoisePropagation, IsotropicReductionIsTheRmsOfTheTraces) {
  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  JointLog log;
  log.source = "x";
  log.joint_names = chain.joint_names();
  log.t = {0.0, 0.1};
  log.lines = {2, 3};
  log.q.resize(2, 6);
  log.q << 0, -1.57, 1.57, -1.57, -1.57, 0, 0.5, -1.0, 1.2, -1.8, -1.4, 0.4;
  const Eigen::VectorXd sigma = Eigen::VectorXd::Constant(6, 1e-4);
  const PropagatedNoise n = propagate_joint_noise(chain, {log}, sigma);
  double p = 0, r = 0;
  for (int i = 0; i < 2; ++i) {
    const PoseCovariance S = pose_covariance(chain, log.sample(static_cast<std::size_t>(i)), sigma);
    p += S.topLeftCorner<3, 3>().trace() / 6.0;
    r += S.bottomRightCorner<3, 3>().trace() / 6.0;
  }
  EXPECT_NEAR(n.isotropic.position_std, std::sqrt(p), 1e-18);
  EXPECT_NEAR(n.isotropic.orientation_std, std::sqrt(r), 1e-18);
  EXPECT_EQ(n.isotropic.samples, 2u);
  EXPECT_LE(n.position_std_min, n.isotropic.position_std);
  EXPECT_GE(n.position_std_max, n.isotropic.position_std);
  EXPECT_GT(n.position_anisotropy, 1.0);
  // With equal joint noise, every joint turns the tool by sigma about a unit
  // axis: the orientation variance per axis is 6 sigma^2 / 3 whatever q is.
  EXPECT_NEAR(n.isotropic.orientation_std, std::sqrt(2.0) * 1e-4, 1e-15);
}

}  // namespace
}  // namespace contactid::robot
