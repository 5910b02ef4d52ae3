// The values a window fit holds fixed, and the prior rows that let them move
// within their uncertainty: shared by the offline scores (state_scores.cpp),
// the streaming scorer and its tests' oracle, so that all three tie the same
// unknowns to the same rows.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "contactid/segment/state_scores.hpp"

namespace contactid {

/// The unknowns split into those `fixed` names and the rest, with the prior
/// rows over the columns [free, fixed]: [0 | L^-1] with C_f = L L^T the
/// fixed values' covariance, so that their deviations d are unknowns of every
/// window tied to zero by L^-1 d = 0 (their error is shared by all samples:
/// it belongs in the fit, not in each sample's noise). No prior rows where
/// C_f is not positive definite.
struct FixedSplit {
  std::vector<Eigen::Index> fixed, free;  ///< columns of the unknowns, ascending
  Eigen::VectorXd fixed_values;           ///< in the order of `fixed`
  Eigen::MatrixXd prior;                  ///< fixed.size() x unknowns, or empty
};

/// Only the first `fixable` unknowns may be fixed (the streaming scorer
/// fixes globals only); the rest stay free whatever `fixed` names.
FixedSplit split_fixed(const std::vector<std::string>& unknowns, const FixedValues& fixed,
                       std::size_t fixable);

}  // namespace contactid
