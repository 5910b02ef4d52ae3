// Where a contact began. The peg comes down onto the surface from rest
// (zero velocity, and for a minimum-jerk motion zero acceleration), so
// before the touch-down the contact's exact condition fails only as the
// square or the cube of the time to it, and the decoder, which weighs each
// sample on its own, places the change where that failure leaves the noise,
// or after a bounce in the first samples of c1 (docs/accuracy.md, "Where a
// contact begins"). The samples before the change, where the failure has
// grown, still say when it ended: fitted with a hinge, a constant from the
// onset t0 on and the constant plus a polynomial in (t0 - t) with no
// constant or linear term before it, the failure extrapolates to t0. The
// fit works mirrored too (a contact left from rest, OnsetSide::leaving), but
// there it placed the changes later than the decoder; at changes between
// contact states, fitted to the contacts the later state adds, it moved
// c2 -> c23 late and c1 -> c2 early (docs/accuracy.md). So place_onsets
// moves only free -> contact changes.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/segment/pose_noise.hpp"
#include "contactid/segment/state_decoder.hpp"
#include "contactid/segment/state_scores.hpp"

namespace contactid {

/// Which side of the onset the contact holds on.
enum class OnsetSide {
  leaving,   ///< holds before t0, fails after it (a contact -> free change)
  reaching,  ///< fails before t0, holds after it (free -> a contact)
};

struct OnsetFit {
  bool found = false;
  double onset = 0.0;                   ///< t0, one of the candidates
  double sum_of_squares = 0.0;          ///< of the hinge fit at t0
  std::vector<double> sums_of_squares;  ///< at each candidate, in their order
  double without_onset = 0.0;           ///< of c0 alone (no failure in reach)
};

/// The hinge fit of whitened residuals e (one row per sample at times t,
/// any number of columns; a row with a non-finite entry is left out):
///     e_i = c0 + c2 tau_i^2 + c3 tau_i^3,   tau_i = max(0, t_i - t0)
/// (for `reaching`, max(0, t0 - t_i)), with c0, c2, c3 vectors per column,
/// least squares. c0 takes what holds the contact's residual off zero
/// (parameter error, compliance). Returns the candidate t0 of the least sum
/// of squares; among equal ones the first. found is false with fewer usable
/// samples than 3 + 2 or no candidates. \throw std::invalid_argument when t
/// and e differ in length.
OnsetFit fit_onset(std::span<const double> t, const Eigen::MatrixXd& e,
                   std::span<const double> candidates, OnsetSide side);

/// Settings of place_onsets.
struct OnsetSettings {
  /// How far (seconds) a contact's start may move after the decoded change,
  /// and half as far before it; the fit reads this far into the free motion
  /// and twice this far into the contact. 0: off.
  double reach_seconds = 0.0;
};

/// `labels` (one input's, the network's state names) with each change from
/// free to a contact state whose contacts all have exact conditions moved
/// to its fitted onset (fit_onset, `reaching`; candidate onsets a quarter
/// sample apart, one a sample apart where that would be more than ~400),
/// the conditions evaluated at `estimate`'s parameters (their values only)
/// and whitened by `noise` as the exact scores do (ExactConditionScorer),
/// the free side read only as far as the failure stays under 30 noise stds.
/// Changes to free stay (above). A change also stays where it is when the
/// hinge's growth explains less than 25 noise variances beyond c0 alone (the
/// approach not seen), when the hinge leaves more than 3 per residual (the
/// contact does not hold at these estimates), when a parameter the
/// conditions read is not estimated, or when a run would become shorter than
/// network.min_duration. Returns how
/// many changes moved in `moved` when given. \throw std::invalid_argument
/// when labels and poses differ in length.
std::vector<std::string> place_onsets(const std::vector<std::string>& labels,
                                      std::span<const PoseMatrix> poses,
                                      const std::vector<StateModel>& states,
                                      const DecoderNetwork& network,
                                      const EstimationResult& estimate, const PoseNoise& noise,
                                      const ScoreSettings& scores, const OnsetSettings& settings,
                                      std::size_t* moved = nullptr);

}  // namespace contactid
