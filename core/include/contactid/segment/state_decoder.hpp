// The task network's decision among the contact states (DESIGN.md section 4):
// the most likely state sequence given per-sample scores, the allowed
// transitions and a minimum segment duration (Viterbi over the network, each
// state expanded into a chain of min_duration sub-states so that the minimum
// is exact rather than a post-filter).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace contactid {

struct DecoderNetwork {
  std::vector<std::string> states;
  /// allowed[from][to]: a change from state `from` to state `to` may happen.
  std::vector<std::vector<unsigned char>> allowed;
  std::size_t initial = 0;       ///< the state a trial starts in
  std::size_t min_duration = 1;  ///< samples per run, >= 1
  double switch_cost = 50.0;     ///< subtracted per change of state (a dwell-time prior)
  double initial_cost = 10.0;    ///< subtracted when a trial starts elsewhere than `initial`
  /// Lift-off (a bounce): a sample of a state marked in `may_lift_off` may
  /// have lost its contact for a moment and look like the reference state
  /// (score 0) at this log-prior cost, without the run ending. Its emission
  /// is then log(exp(score) + exp(-lift_off_cost)) (the mixture), so a
  /// contact's run survives a bounce shorter than the minimum duration
  /// instead of starting after it. Infinity (the default): no lift-off.
  double lift_off_cost = std::numeric_limits<double>::infinity();
  std::vector<unsigned char> may_lift_off;  ///< per state; empty: none may
};

/// A sample's emission of state s as the decoder uses it: NaN is -infinity,
/// and a state that may lift off has the mixture above. Shared by the
/// decoder, the posteriors and the streaming filter.
double decoder_emission(double score, const DecoderNetwork& network, std::size_t s);

/// Maximises sum_i e(i, s_i) - switch_cost * (number of changes) -
/// initial_cost * [s_0 != initial] over the sequences whose changes are all
/// allowed and whose runs all last at least min_duration samples (an input
/// shorter than that is one run). Ties go to staying, then to the lower
/// state index; e is decoder_emission of the scores (NaN counts as
/// -infinity). Returns one state
/// index per sample; empty for no samples.
std::vector<std::size_t> decode_states(const Eigen::MatrixXd& scores,
                                       const DecoderNetwork& network);

/// Per-sample state probabilities (n x states) under the distribution that
/// gives each valid sequence a probability proportional to exp(its decode
/// objective above): the scores as log-likelihood ratios, the switch and
/// initial costs as log-priors, the minimum duration and the transitions as
/// hard constraints. Forward-backward over the same expanded chain, in log
/// space. Rows sum to 1; empty for no samples. They are as confident as the
/// scores are independent: scores of neighbouring samples share windows, so
/// read them as a ranking of the alternatives, not as calibrated odds.
///
/// Memory: the forward values of every sample and sub-state (samples x
/// states x min_duration) are kept while they number at most `max_stored`;
/// beyond that only sqrt(samples) checkpoints are, and the blocks between
/// them are computed again on the way back (one more forward pass), with the
/// same result to the bit. On `threads` threads (0: every core) the blocks'
/// marginals are taken in parallel, with the same result to the bit.
inline constexpr std::size_t kPosteriorStoredValues = std::size_t{1} << 22;  // 32 MB
Eigen::MatrixXd state_posteriors(const Eigen::MatrixXd& scores, const DecoderNetwork& network,
                                 std::size_t max_stored = kPosteriorStoredValues,
                                 unsigned threads = 1);

/// The forward recursion of state_posteriors, one sample at a time, shared
/// with the streaming filter (stream/forward_filter.hpp). The expanded chain
/// has `chain` sub-states per state (the minimum duration, possibly clamped),
/// sub-state k of state s at s * chain + k; alpha holds, per sub-state, the
/// log of the summed weight of the valid prefixes ending there, this
/// sample's scores included. `scores` is one sample's score per state (NaN
/// counts as -infinity). forward_first starts a trial; forward_next extends
/// `previous` by one sample. Spans hold states * chain values.
void forward_first(std::span<const double> scores, const DecoderNetwork& network, std::size_t chain,
                   std::span<double> alpha);
void forward_next(std::span<const double> previous, std::span<const double> scores,
                  const DecoderNetwork& network, std::size_t chain, std::span<double> alpha);

}  // namespace contactid
