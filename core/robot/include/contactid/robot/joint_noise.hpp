// Joint encoder noise propagated to the tool pose.
//
// Model: every joint reading is the true value plus independent Gaussian noise
// of std sigma_j, independent from sample to sample. To first order the pose
// error of G is J(q) dq with the geometric Jacobian at G (kinematic_chain.hpp),
// so its covariance is J diag(sigma^2) J^T: 6 x 6, rows and columns (position
// of G's origin in the base frame, m; rotation vector in the base frame, rad).
//
// The pipeline's noise model (segment/pose_noise.hpp) is isotropic and the same
// for every sample: one position std, one orientation std. The reduction below
// keeps the average noise power: position_std^2 = mean over samples of
// trace(Sigma_pp) / 3, orientation_std^2 = mean of trace(Sigma_rr) / 3. What it
// loses: the direction of the noise (an arm's position noise is far from
// isotropic, largest across the reach), its change with the configuration over
// the trajectory, and the correlation between position and orientation (a wrist
// joint turns the tool about its axis and moves its origin together). The
// summary says how large those are (min / max over samples, anisotropy).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "contactid/robot/joint_log.hpp"
#include "contactid/robot/kinematic_chain.hpp"
#include "contactid/segment/pose_noise.hpp"

namespace contactid::robot {

using PoseCovariance = Eigen::Matrix<double, 6, 6>;

/// J diag(joint_std^2) J^T at q (see above).
PoseCovariance pose_covariance(const KinematicChain& chain, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& joint_std);

struct PropagatedNoise {
  PoseNoise isotropic;  ///< the RMS reduction the pipeline uses; samples = those averaged
  /// Per-sample sqrt(trace / 3), smallest and largest over the samples.
  double position_std_min = 0.0, position_std_max = 0.0;
  double orientation_std_min = 0.0, orientation_std_max = 0.0;
  /// Largest ratio of the largest to the smallest position std over directions
  /// (sqrt of the eigenvalue ratio of Sigma_pp), over the samples.
  double position_anisotropy = 1.0;
};

/// Over every sample of every log.
PropagatedNoise propagate_joint_noise(const KinematicChain& chain,
                                      const std::vector<JointLog>& logs,
                                      const Eigen::VectorXd& joint_std);

}  // namespace contactid::robot
