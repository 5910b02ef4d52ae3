// The running estimate of one contact state's global parameters from the
// samples the stream has decided to be in that state, with O(1) work and
// memory per sample.
//
// Every decided sample's whitened rows (CausalStateScorer::whitened_A/b) go
// into the factor of the state's open segment, whose columns are ordered
// window constants first, then the global parameters. The constants belong
// to that segment only (a rim point, a pivot point): when the segment closes
// they are eliminated, which in the triangular factor is just keeping its
// trailing rows (the information on the globals with the constants fitted
// out, a Schur complement computed by orthogonal rotations), and those rows
// join the state's accumulated information. The estimate is the weighted
// least-squares solution of the accumulated rows, the open segment's
// eliminated rows and, when a prior is given, the prior's rows
// (x_j - v_j) / std_j = 0; its covariance is the inverse information, the
// noise model taken as right (no scaling by the residual).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <map>
#include <string>

#include "contactid/window/row_factor.hpp"

namespace contactid::stream {

struct GlobalEstimate {
  bool identifiable = false;  ///< full rank among the globals
  Eigen::VectorXd value, std;
  double condition = 0.0;    ///< column-scaled, of the globals' information
  std::size_t samples = 0;   ///< samples that gave rows, all segments
  std::size_t segments = 0;  ///< closed segments plus the open one if it has samples
  /// Every value within the task's `parameters:` bounds (set by StreamEngine):
  /// a state whose estimate is physically impossible (a negative radius) is
  /// evidently not the contact it claims and gives no parameter.
  bool within_bounds = true;
};

class StateInformation {
 public:
  StateInformation() = default;
  /// `prior` (value, std) by global index; a std that is not finite and
  /// positive gives no prior row.
  StateInformation(std::size_t globals, std::size_t locals,
                   const std::map<std::size_t, std::pair<double, double>>& prior);

  /// Adds one sample's whitened rows, columns as CausalStateScorer's:
  /// the globals, then the locals.
  void add(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);
  /// Ends the open segment: its window constants are eliminated and its
  /// information on the globals kept.
  void close_segment();

  GlobalEstimate estimate() const;

 private:
  void add_eliminated(const window::RowFactor& segment, window::RowFactor& into) const;

  std::size_t globals_ = 0, locals_ = 0;
  window::RowFactor accumulated_;  ///< the globals (+ b): prior and closed segments
  window::RowFactor segment_;      ///< the locals, then the globals (+ b): the open segment
  std::size_t samples_ = 0, segments_ = 0, open_samples_ = 0;
};

}  // namespace contactid::stream
