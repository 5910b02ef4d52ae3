#include "contactid/robot/joint_noise.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace contactid::robot {

PoseCovariance pose_covariance(const KinematicChain& chain, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& joint_std) {
  const Jacobian J = chain.jacobian(q);
  return J * joint_std.array().square().matrix().asDiagonal() * J.transpose();
}

PropagatedNoise propagate_joint_noise(const KinematicChain& chain,
                                      const std::vector<JointLog>& logs,
                                      const Eigen::VectorXd& joint_std) {
  PropagatedNoise out;
  constexpr double inf = std::numeric_limits<double>::infinity();
  out.position_std_min = out.orientation_std_min = inf;
  double position_power = 0.0, orientation_power = 0.0;
  std::size_t n = 0;
  for (const JointLog& log : logs) {
    for (std::size_t i = 0; i < log.size(); ++i) {
      const PoseCovariance S = pose_covariance(chain, log.sample(i), joint_std);
      const double p = S.topLeftCorner<3, 3>().trace() / 3.0;
      const double r = S.bottomRightCorner<3, 3>().trace() / 3.0;
      position_power += p;
      orientation_power += r;
      out.position_std_min = std::min(out.position_std_min, std::sqrt(p));
      out.position_std_max = std::max(out.position_std_max, std::sqrt(p));
      out.orientation_std_min = std::min(out.orientation_std_min, std::sqrt(r));
      out.orientation_std_max = std::max(out.orientation_std_max, std::sqrt(r));
      const Eigen::Vector3d ev =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S.topLeftCorner<3, 3>()).eigenvalues();
      if (ev(0) > 0.0)
        out.position_anisotropy = std::max(out.position_anisotropy, std::sqrt(ev(2) / ev(0)));
      else if (ev(2) > 0.0)
        out.position_anisotropy = inf;
      ++n;
    }
  }
  if (n == 0) {
    out.position_std_min = out.orientation_std_min = 0.0;
    return out;
  }
  out.isotropic.position_std = std::sqrt(position_power / static_cast<double>(n));
  out.isotropic.orientation_std = std::sqrt(orientation_power / static_cast<double>(n));
  out.isotropic.samples = n;
  return out;
}

}  // namespace contactid::robot
