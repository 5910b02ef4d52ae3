// Per-sample evidence for a state with only exact conditions
// (StateModel::only_exact_conditions, ContactModel::exact_residual): the
// peg's c4, the tip rim on the hole rim, where two circles touch at a point
// the pose does not locate. Nothing about such a contact can be fitted in a window, so it is
// judged by its condition at the global parameters the segmentation loop has
// estimated from the other states. The residuals r of the state's contacts
// at the sample's pose are whitened by the covariance the pose noise gives
// them to second order (refine/noise_moments.hpp, the refinement's own
// weights) plus what the parameters' uncertainty gives them, J C_g J^T
// (independent per sample: conservative, as that error is shared), less the
// noise's mean shift, and scored as likelihood_scores scores a row:
//     sum_r [ log kappa - (1 - 1/kappa^2) min(e_r^2, cap) / 2 ].
// Where a condition is undefined (the peg's c4 where the tip rim does not
// cross the surface plane) or a parameter it reads is not yet known (the
// loop's first round) the sample scores as every residual at the cap: the
// contact cannot hold there, or cannot be told from the data.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/segment/pose_noise.hpp"
#include "contactid/segment/state_scores.hpp"

namespace contactid {

/// The scores of one state with StateModel::only_exact_conditions() at the
/// values held fixed, set up once (what the conditions read, their values
/// and covariance, the noise's factor), for a whole input or, in a stream,
/// one sample at a time.
class ExactConditionScorer {
 public:
  ExactConditionScorer(const StateModel& state, const FixedValues& fixed, const PoseNoise& noise,
                       const ScoreSettings& settings);

  /// The sample's score as above; fills residual_std and accepted when
  /// given (the sample's RMS whitened residual and its chi^2 test at 99.9%).
  double score(const PoseMatrix& pose, double* residual_std = nullptr,
               unsigned char* accepted = nullptr) const;

  /// The sample's residuals whitened as above, r less the noise's mean
  /// shift through the inverse factor of their covariance; false where the
  /// score is the worst one (a condition undefined, a value not known, an
  /// excluded sample).
  bool whitened(const PoseMatrix& pose, Eigen::VectorXd& e) const;

  Eigen::Index residuals() const { return residuals_; }

 private:
  StateModel state_;                             // a copy: a copied stream engine keeps whole
  std::vector<std::vector<std::size_t>> slots_;  ///< per contact: into the values
  Eigen::Index residuals_ = 0;
  bool known_ = false;  ///< every value the conditions read is held fixed
  Eigen::VectorXd values_;
  Eigen::MatrixXd values_covariance_;
  Eigen::Matrix<double, 6, 6> factor_;
  double log_kappa_, shrink_, cap_, worst_;
};

/// The values of the parameters `state`'s exact conditions read, as
/// `estimate` gives them, each with its variance alone (the estimates'
/// cross-covariances are not kept); those not estimated are left out.
FixedValues exact_parameter_values(const StateModel& state, const EstimationResult& estimate);

/// Scores over an input. Window diagnostics: residual_std and accepted as
/// ExactConditionScorer::score gives them; r2 and condition are NaN (there
/// is no window fit).
StateScores exact_condition_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                                   const FixedValues& fixed, const PoseNoise& noise,
                                   const ScoreSettings& settings);

}  // namespace contactid
