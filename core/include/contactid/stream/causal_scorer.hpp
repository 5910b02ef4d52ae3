// One contact state's evidence per sample as the samples arrive (streaming
// mode): the score of likelihood_scores (state_scores.hpp, same whitening,
// same fixed values with their prior rows, same log-likelihood ratio) but
// taken under the trailing window only, the last `window` samples ending at
// the new one, because no later sample exists yet. The window's factor is
// kept by window::SlidingWindowQR, so the work per sample does not depend on
// the window or on the stream's length.
//
// What differs from the offline scores, and why:
//   * the sample is judged under the best-fitting (smallest chi^2 per degree
//     of freedom) of the trailing windows of `window`, window / 2 and
//     window / 4 samples that end at it, not of the windows of `window`
//     samples containing it (those need samples not yet seen). The shorter
//     ones are what keeps the lag at a boundary short: a window of `window`
//     samples straddles the boundary for `window` - 1 samples after it;
//   * each sample's rows are whitened once, when it arrives, with the row
//     covariance at the unweighted fit of the trailing window then (offline:
//     of the window centred on it); the covariance depends on that fit only
//     through lever arms, so this moves a score by a small fraction;
//   * before `window` samples have arrived, the window holds all of them.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/segment/pose_noise.hpp"
#include "contactid/segment/state_rows.hpp"
#include "contactid/segment/state_scores.hpp"
#include "contactid/window/sliding_window.hpp"

namespace contactid::stream {

struct CausalScore {
  double score = 0.0;       ///< log-likelihood ratio of the sample (state_scores.hpp)
  bool usable = false;      ///< the sample gave whitened rows for this state
  bool within_cap = false;  ///< usable and no row's normalised e^2 reached residual_cap
};

class CausalStateScorer {
 public:
  /// `state` must outlive the scorer. Unknowns named in `fixed` (global
  /// parameters) take those values, tied by their covariance as offline.
  /// `lengths`: the trailing windows' lengths; empty: window, window / 2,
  /// window / 4 (those of at least 3 samples).
  CausalStateScorer(const StateModel& state, const FixedValues& fixed, const PoseNoise& noise,
                    const ScoreSettings& settings, std::vector<std::size_t> lengths = {});

  CausalScore push(const PoseMatrix& pose);
  /// The same from the sensitivities of the state's contacts at the pose
  /// (contacts[c] for the state's contacts[c], contact_sensitivity): the
  /// caller evaluates each contact once per pose for every state sharing it.
  CausalScore push(std::span<const ContactSensitivity* const> contacts);

  /// The last sample's rows of the state, whitened, in the state's own
  /// layout (its global parameters, then one segment's window constants) and
  /// with the original right-hand side (nothing fixed): what an estimate of
  /// every unknown from this sample needs. No rows when it was not usable.
  const Eigen::MatrixXd& whitened_A() const { return Aw_; }
  const Eigen::VectorXd& whitened_b() const { return bw_; }
  std::size_t global_count() const { return globals_; }
  std::size_t local_count() const { return locals_; }
  const std::vector<std::string>& unknowns() const { return unknowns_; }

 private:
  const StateModel& state_;
  StateColumns columns_;
  PoseNoise noise_;
  ScoreSettings settings_;
  std::vector<std::string> unknowns_;
  std::size_t globals_ = 0, locals_ = 0;
  std::vector<Eigen::Index> fixed_cols_, free_cols_;
  Eigen::VectorXd fixed_values_;
  Eigen::MatrixXd prior_;  ///< [0 | L^-1] per fixed value, when their covariance is positive
  window::RowFactor prior_factor_;
  std::size_t expected_rows_ = 0;
  window::SlidingWindowQR unweighted_;             ///< for the covariance's reference unknowns
  std::vector<window::SlidingWindowQR> whitened_;  ///< per length, for the score
  window::RowFactor with_prior_;
  Eigen::MatrixXd Aw_;
  Eigen::VectorXd bw_;
  // Per-sample buffers, kept so that a sample allocates nothing once their
  // sizes are known (the sizes change only where a contact gains or loses rows).
  std::vector<ContactSensitivity> own_;  ///< for push(pose)
  std::vector<const ContactSensitivity*> own_pointers_;
  PoseSensitiveRows sens_;
  Eigen::MatrixXd A_free_, A_fixed_, J_, C_, Aw_fixed_, A_scored_;
  Eigen::VectorXd b_, y_, b_scored_, e_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace contactid::stream
