// Evaluating a sample's exact conditions (ExactSample, refine_problem.hpp):
// the plugins' residuals at the tilted pose, whitened, and their derivatives
// by central differences (the plugin ABI carries values only), shared by the
// Ceres cost, the chi-square and the Cramér-Rao bound.
#pragma once

#include <Eigen/Core>

#include "refine_problem.hpp"

namespace contactid::refinement {

/// The raw residuals of every contact of `state` at `pose` (turned already),
/// contact c reading v[slots[c][j]] as its j-th exact parameter; false where
/// one is undefined or not finite. The segmentation's exact scores use it too.
bool exact_residuals(const StateModel& state, const std::vector<std::vector<std::size_t>>& slots,
                     const PoseMatrix& pose, const double* v, double* out);

/// Whether s's conditions and their parameter derivatives can be evaluated
/// at its measured pose at the values `v` (the Ceres cost needs both).
bool exact_defined(const ExactSample& s, const TiltModel& tilt, const double* v);

/// W (r - shift) at the values `v` of s.blocks (one each), at the sample's
/// measured pose or (`at_weight_pose`) at the pose its neighbours predict;
/// false where a contact's condition is undefined there.
bool whitened_exact(const ExactSample& s, const TiltModel& tilt, const double* v, double* out,
                    bool at_weight_pose = false);

/// The same and its Jacobian by the blocks (s.residuals x s.blocks.size()),
/// central differences with a step of 1e-7 (1 + |value|).
bool whitened_exact_jacobian(const ExactSample& s, const TiltModel& tilt, const double* v,
                             double* out, Eigen::MatrixXd& jacobian, bool at_weight_pose = false);

/// Sets s.whitening and s.shift at the values `v`: the residuals' first
/// and second derivatives along each column of s.factor at the neighbours'
/// pose give their covariance sum_k J_k J_k^T and their mean shift
/// 1/2 sum_k H_k under the noise. false where undefined nearby.
bool refresh_exact_weights(ExactSample& s, const TiltModel& tilt, const double* v);

/// s's block values gathered from all blocks' `values`.
std::vector<double> exact_block_values(const ExactSample& s, const std::vector<double>& values);

}  // namespace contactid::refinement
