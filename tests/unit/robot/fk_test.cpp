// Forward kinematics of the example arm against an independent computation:
// the URDF's joint origins and axes written out by hand as Eigen products
// (parent-to-child = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll) Rot(axis, q), the
// URDF convention), then the Jacobian against finite differences and the
// inverse kinematics against the forward.
#include <gtest/gtest.h>

#include <random>

#include "contactid/robot/kinematic_chain.hpp"
#include "robot_test_support.hpp"

namespace contactid::robot {
namespace {

using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kHalfPi = 1.5707963267948966;

Isometry3d origin(double x, double y, double z, double roll, double pitch, double yaw) {
  Isometry3d T = Isometry3d::Identity();
  T.translation() = Vector3d(x, y, z);
  T.linear() = (AngleAxisd(yaw, Vector3d::UnitZ()) * AngleAxisd(pitch, Vector3d::UnitY()) *
                AngleAxisd(roll, Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

Isometry3d turn(const Vector3d& axis, double q) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = AngleAxisd(q, axis).toRotationMatrix();
  return T;
}

/// base_link -> tool0 of examples/robot/ur5_like.urdf, by hand.
Isometry3d ur5_by_hand(const Eigen::VectorXd& q) {
  const Vector3d Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  return origin(0, 0, 0.089159, 0, 0, 0) * turn(Z, q(0)) *       // shoulder_pan
         origin(0, 0.13585, 0, 0, kHalfPi, 0) * turn(Y, q(1)) *  // shoulder_lift
         origin(0, -0.1197, 0.425, 0, 0, 0) * turn(Y, q(2)) *    // elbow
         origin(0, 0, 0.39225, 0, kHalfPi, 0) * turn(Y, q(3)) *  // wrist_1
         origin(0, 0.093, 0, 0, 0, 0) * turn(Z, q(4)) *          // wrist_2
         origin(0, 0, 0.09465, 0, 0, 0) * turn(Y, q(5)) *        // wrist_3
         origin(0, 0.0823, 0, -kHalfPi, 0, 0);                   // tool0 (fixed)
}

std::vector<Eigen::VectorXd> configurations() {
  std::vector<Eigen::VectorXd> qs;
  Eigen::VectorXd q(6);
  q << 0, 0, 0, 0, 0, 0;
  qs.push_back(q);
  q << 0, -kHalfPi, kHalfPi, -kHalfPi, -kHalfPi, 0;  // the usual "tool down" pose
  qs.push_back(q);
  q << 3.0, -2.5, 2.0, 1.0, -0.5, 6.0;
  qs.push_back(q);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-6.28, 6.28);
  for (int k = 0; k < 20; ++k) {
    for (int j = 0; j < 6; ++j) q(j) = u(rng);
    qs.push_back(q);
  }
  return qs;
}

TEST(RobotForwardKinematics, MatchesTheHandComputationTo1e12) {
  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  ASSERT_EQ(chain.joint_names(), test::kUr5Joints);
  for (const auto& q : configurations()) {
    const Isometry3d kdl = chain.forward(q);
    const Isometry3d hand = ur5_by_hand(q);
    EXPECT_LT((kdl.translation() - hand.translation()).cwiseAbs().maxCoeff(), 1e-12)
        << q.transpose();
    EXPECT_LT((kdl.linear() - hand.linear()).cwiseAbs().maxCoeff(), 1e-12) << q.transpose();
  }
}

TEST(RobotForwardKinematics, AtZeroTheArmIsStretchedAlongX) {
  // A check of the hand computation itself against the published DH lengths:
  // at q = 0 the arm lies along +x (ur_description's layout), the flange at
  // x = |a2| + |a3|, y = the sideways offsets (summing to d4) plus d6, and
  // z = d1 - d5.
  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  const Vector3d p = chain.forward(Eigen::VectorXd::Zero(6)).translation();
  EXPECT_NEAR(p.x(), 0.425 + 0.39225, 1e-12);
  EXPECT_NEAR(p.y(), 0.10915 + 0.0823, 1e-12);
  EXPECT_NEAR(p.z(), 0.089159 - 0.09465, 1e-12);
}

TEST(RobotForwardKinematics, ToolOffsetMovesGInTheToolFrame) {
  KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  const Isometry3d offset = origin(0.01, -0.02, 0.15, 0.1, -0.2, 0.3);
  chain.set_tool_offset(offset);
  for (const auto& q : configurations()) {
    const Isometry3d expected = ur5_by_hand(q) * offset;
    const Isometry3d got = chain.forward(q);
    EXPECT_LT((got.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(RobotJacobian, MatchesFiniteDifferencesAtG) {
  KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  chain.set_tool_offset(origin(0, 0, 0.1, 0, 0, 0));
  const double h = 1e-6;
  for (const auto& q : configurations()) {
    const Jacobian J = chain.jacobian(q);
    for (int j = 0; j < 6; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const Isometry3d Tp = chain.forward(qp), Tm = chain.forward(qm);
      const Vector3d v = (Tp.translation() - Tm.translation()) / (2 * h);
      const AngleAxisd dR(Tp.linear() * Tm.linear().transpose());
      const Vector3d w = dR.angle() * dR.axis() / (2 * h);
      EXPECT_LT((J.col(j).head<3>() - v).norm(), 1e-7) << "joint " << j;
      EXPECT_LT((J.col(j).tail<3>() - w).norm(), 1e-7) << "joint " << j;
    }
  }
}

TEST(RobotInverseKinematics, RecoversAPoseNearTheSeedTo1e12) {
  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  Eigen::VectorXd q(6);
  q << 0.1, -1.4, 1.7, -1.9, -1.55, 0.2;
  const Isometry3d target = chain.forward(q);
  Eigen::VectorXd seed = q;
  seed.array() += 0.05;
  const auto solved = chain.inverse(target, seed);
  ASSERT_TRUE(solved.has_value());
  const Isometry3d got = chain.forward(*solved);
  EXPECT_LT((got.matrix() - target.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((*solved - q).cwiseAbs().maxCoeff(), 1e-9);  // the same branch
}

TEST(RobotInverseKinematics, UnreachablePoseGivesNothing) {
  const KinematicChain chain = load_kinematic_chain(test::kUr5, "base_link", "tool0");
  Isometry3d far = Isometry3d::Identity();
  far.translation() = Vector3d(3.0, 0.0, 0.0);  // the reach is under 1 m
  EXPECT_FALSE(chain.inverse(far, Eigen::VectorXd::Zero(6)).has_value());
}

}  // namespace
}  // namespace contactid::robot
