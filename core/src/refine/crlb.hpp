// The Cramér-Rao bound of the refinement's model, computed from scratch: the
// Fisher information sum_i J_i^T J_i with J_i = -L_i^-1 A_i dy_i/d(blocks),
// the whitening L_i held at the estimate (to first order the information of
// the implicit model b(pose) = A(pose) y with the true poses as nuisance),
// then inverted. Independent of Ceres (analytic partials, no autodiff), so it
// checks ceres::Covariance and measures the two-pass stds.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "refine_problem.hpp"

namespace contactid::refinement {

struct Information {
  Eigen::MatrixXd fisher;      ///< blocks x blocks
  Eigen::MatrixXd covariance;  ///< its inverse; empty when singular
  /// Column-scaled condition number of the whitened Jacobian
  /// (sqrt of the scaled information's eigenvalue ratio).
  double condition_number = 0.0;
  /// The worst-determined direction, as "0.71*a + 0.71*b" over block names.
  std::string weakest_direction;
};

/// The samples' terms are computed on `threads` threads (0: every core) and
/// summed in sample order: the same information for any number.
Information fisher_information(const Problem& problem, const std::vector<double>& values,
                               double condition_limit, unsigned threads = 1);

}  // namespace contactid::refinement
