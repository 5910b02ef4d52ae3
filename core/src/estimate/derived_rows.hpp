// Derived quantities (ContactModel::derive, e.g. peg_radius = hypot(u, v) of
// a fixed-point contact) of one contact in one segment of a state's solution,
// and their combination over segments: shared by the two-pass estimate and
// the joint refinement.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/estimate/labelled_estimation.hpp"

namespace contactid {

/// One derived quantity: its value and its gradient over all unknowns of the
/// state's system.
struct DerivedRow {
  std::string name;
  double value;
  Eigen::RowVectorXd gradient;
};

/// The derived quantities of contact `contact_index` in segment
/// `segment_slot` of `sol` (laid out as `layout`). Throws PluginError when the
/// plugin derives a non-finite value or gradient.
std::vector<DerivedRow> derived_rows(const StateModel& state, const StateLayout& layout,
                                     const Solution& sol, std::size_t segment_slot,
                                     std::size_t contact_index);

/// Generalised-least-squares mean of correlated estimates of one quantity,
/// `cov` the covariance of the unknowns the gradients are over.
ParameterEstimate combine(const std::vector<DerivedRow>& rows, const Eigen::MatrixXd& cov,
                          const std::string& source);

}  // namespace contactid
