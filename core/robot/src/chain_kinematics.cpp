// Forward kinematics, the Jacobian and inverse kinematics of a KinematicChain.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntarray.hpp>
#include <stdexcept>

#include "chain_impl.hpp"

namespace contactid::robot {
namespace {

KDL::JntArray to_joint_array(const Eigen::VectorXd& q, std::size_t dof) {
  if (static_cast<std::size_t>(q.size()) != dof)
    throw std::invalid_argument("joint vector of size " + std::to_string(q.size()) +
                                " for a chain of " + std::to_string(dof) + " joints");
  KDL::JntArray out(static_cast<unsigned int>(dof));
  out.data = q;
  return out;
}

/// (position error, rotation vector error), both in the base frame.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target,
                                       const Eigen::Isometry3d& actual) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - actual.translation();
  const Eigen::AngleAxisd turn(target.linear() * actual.linear().transpose());
  e.tail<3>() = turn.angle() * turn.axis();
  return e;
}

}  // namespace

KDL::Frame to_kdl(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& R = pose.linear();
  const Eigen::Vector3d& p = pose.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d to_eigen(const KDL::Frame& frame) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = frame.M(r, c);
    pose.translation()(r) = frame.p(r);
  }
  return pose;
}

void KinematicChain::Impl::rebuild_with_offset() {
  chain = robot_chain;
  chain.addSegment(KDL::Segment("G", KDL::Joint(KDL::Joint::Fixed), to_kdl(tool_offset)));
}

void KinematicChain::set_tool_offset(const Eigen::Isometry3d& tool_to_g) {
  impl_->tool_offset = tool_to_g;
  impl_->rebuild_with_offset();
}

const Eigen::Isometry3d& KinematicChain::tool_offset() const { return impl_->tool_offset; }

Eigen::Isometry3d KinematicChain::forward(const Eigen::VectorXd& q) const {
  KDL::ChainFkSolverPos_recursive solver(impl_->chain);
  KDL::Frame frame;
  if (solver.JntToCart(to_joint_array(q, dof()), frame) < 0)
    throw std::runtime_error("KDL forward kinematics failed on " + impl_->source);
  return to_eigen(frame);
}

Jacobian KinematicChain::jacobian(const Eigen::VectorXd& q) const {
  KDL::ChainJntToJacSolver solver(impl_->chain);
  KDL::Jacobian J(static_cast<unsigned int>(dof()));
  if (solver.JntToJac(to_joint_array(q, dof()), J) < 0)
    throw std::runtime_error("KDL Jacobian failed on " + impl_->source);
  return J.data;
}

std::optional<Eigen::VectorXd> KinematicChain::inverse(const Eigen::Isometry3d& target,
                                                       const Eigen::VectorXd& seed,
                                                       double tolerance) const {
  // Position and orientation weighted alike (KDL's default weights the
  // rotation by 0.01, which stops far from the 1e-12 the joint logs need).
  const Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
  KDL::ChainIkSolverPos_LMA lma(impl_->chain, weights, 1e-14, 500, 1e-16);
  KDL::JntArray q_out(static_cast<unsigned int>(dof()));
  if (lma.CartToJnt(to_joint_array(seed, dof()), to_kdl(target), q_out) < 0 &&
      !q_out.data.allFinite())
    return std::nullopt;
  // LMA's stopping rule is on its own damped step; a few Newton steps on the
  // exact Jacobian bring the residual to rounding.
  Eigen::VectorXd q = q_out.data;
  for (int step = 0; step < 20; ++step) {
    const Eigen::Matrix<double, 6, 1> e = pose_error(target, forward(q));
    if (e.norm() <= tolerance) return q;
    q += jacobian(q).completeOrthogonalDecomposition().solve(e);
  }
  if (pose_error(target, forward(q)).norm() <= tolerance) return q;
  return std::nullopt;
}

}  // namespace contactid::robot
