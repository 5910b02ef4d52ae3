// An overdetermined linear system b = A x with the bookkeeping the solvers
// and diagnostics need: which unknown each column is, which "kind" each row is
// (for R^2 centred per kind) and which sample it came from (rows of one sample
// share its pose noise, so the covariance clusters them).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace contactid {

struct LinearSystem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  std::vector<int> row_kind;    ///< e.g. contact index * 3 + row index within the contact
  std::vector<int> row_sample;  ///< global sample id of the row (cluster for the covariance)
  std::vector<std::string> unknowns;
  /// Instruments for the IV estimator, the shape of A: row i built from the
  /// neighbouring samples of row i's sample (their pose noise is independent
  /// of its own). Empty when not built.
  Eigen::MatrixXd Z;

  Eigen::Index rows() const { return A.rows(); }
  Eigen::Index cols() const { return A.cols(); }
};

}  // namespace contactid
