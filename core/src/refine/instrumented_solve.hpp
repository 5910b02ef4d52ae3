// The rows' joint estimate with instruments: the weighted least-squares
// refinement corrected so that it stays consistent where the motion excites
// the parameters little.
//
// Why: orientation noise enters a row's regressors A as well as b. The
// whitened least squares (Ceres' problem) accounts for that to first order,
// but on nearly upright c23 data (1% clearance: the peg tilts 2-7 deg) what
// is left biases it, and more such data biases it more: peg radius -149 um
// at a std of 54 um over 30 seeds, -325 um with four times the c23 data
// (docs/accuracy.md, "Weak excitation at tight clearance"). Instruments
// remove it, as in the two-pass (solve.hpp): Z_i = the rows' A at the pose
// the neighbours predict, which shares no noise with sample i, so the
// estimating equation
//     sum_i J_Z,i^T W_i e_i(theta) = 0,   e_i = b_i - A_i y_i(theta),
// with W_i the inverse residual covariance at that same predicted pose and
// J_Z,i = -Z_i dy_i/dtheta, has mean zero at the truth for any excitation.
// Solved by Gauss-Newton from the least-squares solution (J_A = -A dy/dtheta
// in place of its derivative); with strong excitation the two agree to a
// fraction of a std and the instrumented one is as precise (default
// insertion: peg radius RMS 44 against 43 um over 30 seeds).
//
// Its covariance is the sandwich M^-1 S M^-T, M = sum J_Z^T W J_A; the meat S
// is the larger of the model's sum J_Z^T W J_Z (times the residuals' excess
// over the noise model, `std_scale^2`) and the clustered empirical one, sum
// over samples of s_i s_i^T with the score s_i = J_Z,i^T W_i e_i: with weak
// excitation the model's meat understates the spread (peg radius 50 um
// against an RMS of 89 um), the empirical one does not (70 um).
//
// A free tilt angle g enters the rows as A + (g - g0) dA_g (and b so);
// J_A's column for it is db_g - dA_g y, and J_Z's the same with the
// derivatives at the neighbours' pose. Least squares with both tilts free
// had peg_length and surface_height -0.40 and +0.40 std off on average over
// twenty logs (labels' segmentation, started at the tilts), the instrumented
// root -0.06 and +0.06 (docs/accuracy.md).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "refine_problem.hpp"

namespace contactid::refinement {

struct InstrumentedSolve {
  bool solved = false;
  std::string reason;          ///< why not, when not solved
  int iterations = 0;          ///< Gauss-Newton steps taken
  Eigen::MatrixXd covariance;  ///< blocks x blocks (model meat, unscaled)
  Eigen::MatrixXd empirical;   ///< blocks x blocks (empirical meat)
};

/// Whether the problem is one the instrumented solve handles: instruments
/// built for every sample with rows (with free tilt angles, their columns
/// at the neighbours' pose too: TiltColumn), and every sample
/// refined by exact conditions marked ExactSample::instrumented (those of a
/// state without rows, beside the rows), whose instrument is its Jacobian at
/// the neighbours' pose.
bool instrumentable(const Problem& problem);

/// Moves `values` from the least-squares solution to the instrumented one.
/// `huber_scale` (noise stds on a sample's whitened residual norm, 0: none)
/// downweights a sample as the least-squares problem's Huber loss does.
/// On failure (M singular on its scaled diagonal, a step not finite, or no
/// settling in 10 steps) `values` are left unchanged and `reason` says why.
/// The samples' scores are computed on `threads` threads (0: every core) and
/// summed in sample order: the same result for any number.
InstrumentedSolve instrumented_solve(const Problem& problem, std::vector<double>& values,
                                     double huber_scale, unsigned threads = 1);

}  // namespace contactid::refinement
