// Where a contact that was left from rest stopped holding. The peg leaves a
// contact with a smooth start (zero velocity, and for a minimum-jerk motion
// zero acceleration), so the contact's exact condition fails at first only
// as the square or the cube of the time since: 0.1 s after the peg left the
// hole the failure is about one noise std at 0.05 mm, and the decoder, which
// weighs each sample on its own, ends the contact 2-7 samples late
// (docs/accuracy.md, "What the poses can tell at a boundary"). The samples
// after it, where the failure has grown, still say when it began: fitted
// with a hinge, zero up to the onset t0 and a polynomial in (t - t0) without
// a constant or linear term after it, the failure extrapolates back to t0.
// The same holds mirrored where a contact is reached from rest, and that is
// where it is used: the peg comes down onto the surface at rest, and a
// bounce in the first samples of c1 made the decoder start c1 after it.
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
/// the conditions evaluated at `estimate`'s parameters and whitened by
/// `noise` as the exact scores do (ExactConditionScorer). Changes to free
/// stay: where the peg leaves a contact the failure of its condition did
/// not extrapolate (docs/accuracy.md, "Where a contact begins"). No run
/// becomes shorter than network.min_duration, and a change stays where it
/// is when a parameter the conditions read is not estimated. Returns how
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
