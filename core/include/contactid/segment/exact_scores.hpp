// Per-sample evidence for a state whose contacts give no rows and only an
// exact condition (ContactModel::exact_residual): the peg's c4, the tip rim
// on the hole rim, where two circles touch at a point the pose does not
// locate. Nothing about such a contact can be fitted in a window, so it is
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

#include <span>
#include <string>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/segment/pose_noise.hpp"
#include "contactid/segment/state_scores.hpp"

namespace contactid {

/// True when every contact of `state` has an exact condition and none gives
/// rows at any of `poses` (contact_rows declines them all): the state is then
/// scored by exact_condition_scores. A state without contacts is not.
bool scored_by_exact_conditions(const StateModel& state,
                                std::span<const std::vector<PoseMatrix>> poses);

/// The same rule for a stream, which cannot look at every pose first: every
/// contact has an exact condition and the state has no unknowns at all (no
/// global parameters, no window constants) for rows to determine. For the
/// peg's c4 the two agree.
bool scored_by_exact_conditions(const StateModel& state);

/// The global parameters the contacts' exact conditions read, each once, in
/// the order of first use.
std::vector<std::string> exact_parameter_names(const StateModel& state);

/// Scores as above. Window diagnostics: residual_std is the sample's RMS
/// whitened residual, accepted its chi^2 test at 99.9%; r2 and condition are
/// NaN (there is no window fit).
StateScores exact_condition_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                                   const FixedValues& fixed, const PoseNoise& noise,
                                   const ScoreSettings& settings);

}  // namespace contactid
