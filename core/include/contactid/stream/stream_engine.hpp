// The streaming estimator (issue 5 item 3, issue 10 items 2 and 6): pose
// samples in, one at a time; per sample the causal state posterior of the
// task network, the current state (its argmax) and the current estimates of
// the global parameters. No look-ahead, and memory independent of the
// stream's length: per contact state two moving-window factors and two
// information factors, the filter's one vector, the warm-up buffer.
//
// Per sample:
//   1. every contact state scores the sample under its trailing window
//      (CausalStateScorer); the free state scores 0;
//   2. the forward filter of the network takes the scores (ForwardFilter);
//   3. the state of largest posterior is the decision; when it changes, the
//      previous state's open segment closes (StateInformation), and the
//      sample's whitened rows of the decided state join its open segment,
//      unless a row reached the residual cap (a glitch must not move the
//      estimate; the offline outlier screen needs look-ahead).
//
// The pose noise is the configured one, or estimated once (estimate_pose_noise)
// from the first `warm_up` samples: until then samples are only buffered and
// reported as warming up; then the buffered samples are run through steps
// 1-3 at once and the stream continues from there.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "contactid/segment/exact_scores.hpp"
#include "contactid/segment/segmentation.hpp"
#include "contactid/stream/causal_scorer.hpp"
#include "contactid/stream/forward_filter.hpp"
#include "contactid/stream/state_information.hpp"

namespace contactid::stream {

/// Samples of the noise warm-up when the task gives no noise: 2 s at 50 Hz,
/// enough for estimate_pose_noise (9 per estimate) to be within ~15%.
inline constexpr std::size_t kDefaultWarmUp = 100;

struct StreamSetup {
  std::vector<StateModel> states;  ///< the network's order; free ones have no contacts
  DecoderNetwork network;
  ScoreSettings scores;            ///< window, outlier_scale, residual_cap (alignment: trailing)
  std::optional<PoseNoise> noise;  ///< configured; estimated from the warm-up when absent
  std::size_t warm_up = kDefaultWarmUp;
  /// Per state (may be empty): global parameters held at a prior's values,
  /// with its covariance (FixedValues), while scoring. The same values, with
  /// the stds of the covariance's diagonal, are the prior the state's
  /// estimates start from and update.
  std::vector<FixedValues> fixed;
  double max_std = 1.0;          ///< a parameter with a larger std is not reported
  EstimationOptions estimation;  ///< the parameters' plausibility bounds (within_bounds)
};

/// The stream setup a task asks for (its segmentation settings and noise).
StreamSetup stream_setup(const TaskConfig& task, std::vector<StateModel> states);

struct StreamStep {
  std::size_t sample = 0;         ///< 0-based index in the stream
  bool warming_up = false;        ///< the noise is not known yet: no scores
  std::size_t state = 0;          ///< the network's index of the decided state
  std::vector<double> posterior;  ///< per state, the causal posterior
};

struct ParameterEstimate {
  double value = 0.0;
  double std = 0.0;
  std::string source;  ///< the state whose estimate has the smallest std
};

class StreamEngine {
 public:
  /// \throw std::invalid_argument when the setup's states and network differ.
  explicit StreamEngine(StreamSetup setup);

  /// Takes the next sample (t strictly increasing: the reader checks it).
  /// \throw NotIdentifiable when the warm-up has buffered 10 x warm_up
  ///        samples and still cannot estimate the noise.
  const StreamStep& push(const PoseMatrix& pose);
  /// At the end of the stream: a warm-up still pending is finished with
  /// what arrived. Returns false when the noise could not be estimated from
  /// it (fewer than 9 usable samples): no scores were made.
  bool finish();

  /// Per global parameter, the estimate of smallest std among the states
  /// that determine it (std <= max_std) with all their values within the
  /// parameters' bounds, from the samples decided so far.
  std::map<std::string, ParameterEstimate> estimates() const;
  /// Per contact state, its own estimate (globals in global_names order).
  GlobalEstimate state_estimate(std::size_t state) const;
  const std::vector<std::string>& global_names(std::size_t state) const;

  const StreamStep& last() const { return step_; }
  std::size_t samples() const { return samples_; }
  bool warming_up() const { return !noise_; }
  const std::optional<PoseNoise>& noise() const { return noise_; }
  bool noise_estimated() const { return noise_estimated_; }
  const StreamSetup& setup() const { return setup_; }

 private:
  void start(const PoseNoise& noise);
  void score(const PoseMatrix& pose);
  void changed(std::size_t state);
  const GlobalEstimate& cached_estimate(std::size_t state) const;

  StreamSetup setup_;
  std::optional<PoseNoise> noise_;
  bool noise_estimated_ = false;
  std::vector<PoseMatrix> warm_up_;
  std::vector<std::optional<CausalStateScorer>> scorers_;
  // Per state with only exact conditions (segment/exact_scores.hpp): scored
  // one sample at a time at the prior's values, with no rows to estimate from.
  std::vector<std::optional<ExactConditionScorer>> exact_scorers_;
  // The distinct contacts of all states (c2 and c3 also make up c23): each
  // one's rows and pose derivatives are evaluated once per sample, and every
  // state that has it is assembled from them.
  // Indices, not pointers, so that a copied engine stays whole.
  std::vector<std::pair<std::size_t, std::size_t>> contacts_;  ///< (state, contact) of each
  std::vector<ContactSensitivity> sensitivities_;              ///< per contacts_, this sample's
  std::vector<std::vector<std::size_t>> state_contacts_;       ///< per state: into contacts_
  std::vector<const ContactSensitivity*> pointers_;            ///< scratch for one state's
  std::vector<StateInformation> information_;
  // estimates() is asked for after every sample, but a state's information
  // changes only when a sample is decided to be in it or its segment closes:
  // the estimates are kept until then (their fit has the SVD of a condition).
  // Filled by the const accessors: one engine is not for concurrent readers.
  mutable std::vector<std::optional<GlobalEstimate>> estimate_cache_;
  mutable std::optional<std::map<std::string, ParameterEstimate>> estimates_cache_;
  std::vector<std::vector<std::string>> globals_;
  ForwardFilter filter_;
  std::vector<double> scores_;
  std::vector<unsigned char> within_cap_;
  std::optional<std::size_t> decided_;
  StreamStep step_;
  std::size_t samples_ = 0;
};

}  // namespace contactid::stream
