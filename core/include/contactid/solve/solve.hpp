// Solvers for b = A x: least squares (LS) and mixed LS-TLS, with the
// diagnostics segmentation and reporting need.
//
// Contract:
// * LS minimises |b - A x|^2, solved by SVD of the column-scaled A.
// * Mixed LS-TLS (Van Huffel & Vandewalle 1991): columns that hold no
//   measurement are kept exact and the others, with b, are corrected in the
//   total-least-squares sense. A column is exact when, within each row kind,
//   all its entries are equal (e.g. the constant 1 of surface_height), which
//   is what a column computed from no pose looks like. TLS is applied to the
//   unscaled data, as in the paper; it assumes equal error variances in the
//   noisy columns and b.
// * IV (instrumental variables): x = (Z^T A)^-1 Z^T b with the instruments Z
//   of the system (rows built from the neighbouring samples). Orientation
//   noise enters A as well as b, and LS then shrinks the coefficients of
//   noisy columns (errors-in-variables attenuation: with the tangency models
//   near upright, the peg radius in c23 collapses towards 0). With pose noise
//   independent from sample to sample the instruments are uncorrelated with
//   a row's own noise, so IV is consistent where LS is not; its covariance is
//   the clustered sandwich (Z^T A)^-1 (sum_s Z_s^T e_s e_s^T Z_s) (A^T Z)^-1.
// * Errors in variables: with instruments available, the noise in A is
//   estimated from A - Z (second differences along the trajectory) and the
//   system is not identifiable when, in some direction, more than
//   max_regressor_noise_share of A^T A is that noise: there the motion does
//   not determine the unknowns, the noise only seems to (LS is attenuated by
//   that share, and IV's instruments are weak).
// * R^2 = 1 - SSR / SST, SST taken about the mean of each row kind.
// * condition_number: of A with columns scaled to unit norm (scale free).
// * Identifiability is decided on the unscaled singular values: a direction
//   with sigma_i < rank_tolerance * sigma_max is not determined by the data
//   (a column that is zero up to rounding would look fine after scaling), and
//   neither is one whose standard deviation exceeds max_std. Such a solution
//   has identifiable = false, no x and no covariance, and names the
//   directions in terms of the unknowns.
// * covariance: the cluster-robust sandwich (A^T A)^-1 (sum_s A_s^T e_s e_s^T
//   A_s) (A^T A)^-1 with the CR1 small-sample factor, clustering the rows of
//   one sample, which share its pose noise and need not have equal variances;
//   with fewer than 2 (n + 1) samples, the classical s^2 (A^T A)^-1. Rows of
//   one sample must be consecutive (build_state_system writes them so).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "contactid/solve/block_system.hpp"
#include "contactid/solve/linear_system.hpp"

namespace contactid {

enum class Estimator { ls, tls, iv };

struct SolveOptions {
  Estimator estimator = Estimator::ls;
  double rank_tolerance = 1e-9;
  double max_std = 1.0;
  /// Largest tolerated share of the regressors' information that is noise
  /// (needs the system's instruments Z; see regressor_noise_share below).
  double max_regressor_noise_share = 0.1;
};

struct Solution {
  bool identifiable = false;
  std::vector<std::string> unknowns;
  Eigen::VectorXd x;           ///< empty unless identifiable
  Eigen::MatrixXd covariance;  ///< empty unless identifiable
  double r2 = std::numeric_limits<double>::quiet_NaN();
  double condition_number = std::numeric_limits<double>::infinity();
  double residual_std = std::numeric_limits<double>::quiet_NaN();
  std::size_t rows = 0;
  std::size_t samples = 0;
  std::string covariance_method;  ///< "cluster-robust" or "classical"
  /// Worst-direction share of A^T A due to noise in A (0 when Z is absent).
  double regressor_noise_share = 0.0;
  std::vector<std::string> unidentifiable;  ///< directions, e.g. "0.71*c1.u + 0.71*c1.v"
  std::string reason;                       ///< why not identifiable

  double std_of(std::size_t i) const;
  int index_of(const std::string& unknown) const;
};

/// Each function takes the system dense or by row blocks
/// (contactid/solve/block_system.hpp); a dense system is solved through its
/// blocks, so both give the same results.
Solution solve_system(const LinearSystem& system, const SolveOptions& options);
Solution solve_system(const BlockSystem& system, const SolveOptions& options);

/// G * rhs, where G maps b to the estimate (x = G b) for LS and IV; TLS, which
/// is not linear in b, uses the LS gain. Used to propagate the uncertainty of
/// values fixed from elsewhere: moving A_f x_f to the right-hand side changes
/// the estimate by -G A_f dx_f.
Eigen::MatrixXd estimate_gain(const LinearSystem& system, const SolveOptions& options,
                              const Eigen::MatrixXd& rhs);
Eigen::MatrixXd estimate_gain(const BlockSystem& system, const SolveOptions& options,
                              const Eigen::MatrixXd& rhs);

/// R^2 with the total sum of squares centred per row kind.
double centred_r2(const LinearSystem& system, const Eigen::VectorXd& x);
double centred_r2(const BlockSystem& system, const Eigen::VectorXd& x);

/// Which columns hold no measurement (constant within every row kind).
std::vector<bool> exact_columns(const LinearSystem& system);
std::vector<bool> exact_columns(const BlockSystem& system);

/// "0.707*c1.u - 0.707*c1.v": the unknowns that carry a direction.
std::string describe_direction(const Eigen::VectorXd& direction,
                               const std::vector<std::string>& unknowns);

}  // namespace contactid
