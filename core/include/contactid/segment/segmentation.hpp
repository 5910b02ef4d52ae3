// Automatic segmentation with estimation in the loop (paper section 3.3 and
// 4.4, and the loop of DESIGN.md section 4):
//   1. every contact state is scored per sample from moving windows in which
//      all its unknowns are fitted (state_scores.hpp), and the task network
//      decodes the state sequence (state_decoder.hpp);
//   2. the two-pass estimate on that segmentation gives the global
//      parameters (estimate_segments);
//   3. every state is scored again with its global parameters fixed at those
//      values (only window constants fitted: the exact contact conditions
//      then separate the states by orders of magnitude) and decoded again;
//   2-3 repeat until the segmentation stops changing or max_iterations.
// With method = paper only step 1 runs, with the paper's acceptance test.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/segment/onset_placement.hpp"
#include "contactid/segment/state_decoder.hpp"
#include "contactid/segment/state_scores.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid {

struct SegmentationSetup {
  std::vector<StateModel> states;  ///< every state of the network; free ones have no contacts
  DecoderNetwork network;          ///< the same states, in the same order
  ScoreSettings scores;
  SegmentationMethod method = SegmentationMethod::likelihood;
  /// Likelihood method: where the answer's changes of state go
  /// (boundary_placement.hpp), after the loop, which itself runs on the
  /// likeliest sequences; the paper method keeps the likeliest sequence's.
  BoundaryRule boundaries = BoundaryRule::posterior_median;
  std::size_t max_iterations = 10;
  /// The start's support is summed over at most this many windows of
  /// samples (SegmentationSettings::proposal_support_windows); 0: all.
  std::size_t proposal_support_windows = 200;
  /// Likelihood method: the changes from free to a contact moved to the
  /// onset of the contact's failure (onset_placement.hpp), after the
  /// boundaries' rule.
  OnsetSettings onsets;
  std::optional<PoseNoise> noise;  ///< configured; estimated from the data when absent
  EstimationOptions estimation;    ///< for the estimates inside the loop and the final one;
                                   ///< its `threads` also run the scoring
};

/// The setup a task config asks for, with its bound states.
SegmentationSetup segmentation_setup(const TaskConfig& task, std::vector<StateModel> states,
                                     EstimationOptions estimation);

struct SegmentationIteration {
  std::size_t changed_samples = 0;  ///< against the previous iteration (all samples for the first)
  /// Of the decoded segmentation: sum of its scores minus the switch costs.
  double log_likelihood = 0.0;
  /// Per state, the global parameters held fixed while scoring.
  std::map<std::string, std::map<std::string, double>> fixed;
};

struct SegmentationOutcome {
  std::vector<std::vector<std::string>> states;  ///< per input, per sample
  std::vector<Segment> segments;
  /// Per input, per contact state: the final scoring's aligned windows.
  std::vector<std::map<std::string, WindowDiagnostics>> windows;
  /// Per input: samples x states (the network's order), each sample's state
  /// probabilities under the chosen iteration's scores (state_posteriors).
  std::vector<Eigen::MatrixXd> posteriors;
  std::vector<std::string> posterior_states;  ///< the columns of `posteriors`
  std::vector<SegmentationIteration> iterations;
  bool converged = false;  ///< the last iteration changed nothing
  /// The loop came back to an earlier segmentation; `states` is then the
  /// likeliest one seen (log_likelihood), as it is after max_iterations
  /// without convergence. When converged, `states` is the fixed point.
  bool cycled = false;
  std::size_t chosen_iteration = 0;  ///< the iteration `states` comes from
  /// How the changes of `states` were placed: with posterior_median they are
  /// the chosen iteration's decoded changes moved to the posteriors' median
  /// (its log_likelihood is still that of the decoded sequence).
  BoundaryRule boundaries = BoundaryRule::most_likely;
  PoseNoise noise;
  bool noise_estimated = false;
  /// The samples the start's proposals were scored over, of all the inputs'.
  std::size_t proposal_support_samples = 0;
  std::size_t onsets_moved = 0;  ///< changes place_onsets moved, over the inputs
  EstimationResult estimate;     ///< two-pass estimate on the final segmentation
};

/// Throws NotIdentifiable when the noise must be estimated and the inputs
/// are too short for it.
SegmentationOutcome segment_and_estimate(const SegmentationSetup& setup,
                                         const std::vector<std::vector<PoseMatrix>>& poses);

}  // namespace contactid
