// The causal half of the task network's HMM (issue 10, item 2): after each
// sample, the probability of every state given the scores so far, with no
// look-ahead. The recursion is the forward pass of state_posteriors
// (forward_first / forward_next in state_decoder.hpp) over the same expanded
// chain: the transitions and the minimum duration are hard constraints, the
// switch cost a log-prior, the initial state as the network says. Only the
// current sample's log weights are kept, normalised after every step so that
// they stay bounded over any stream length.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "contactid/segment/state_decoder.hpp"

namespace contactid::stream {

class ForwardFilter {
 public:
  /// \throw std::invalid_argument when the network has no states.
  explicit ForwardFilter(DecoderNetwork network);

  /// Takes one sample's score per state (the network's order). When no valid
  /// sequence explains the scores at all (every weight zero), the filter
  /// restarts at this sample as at the start of a trial.
  void push(std::span<const double> scores);

  /// P(state at the last sample | the scores so far), per state; before the
  /// first push, 1 for the initial state.
  const std::vector<double>& posterior() const { return posterior_; }
  /// The state of largest posterior (ties: lower index).
  std::size_t most_likely() const;
  std::size_t samples() const { return samples_; }

 private:
  DecoderNetwork network_;
  std::size_t chain_;
  std::vector<double> alpha_, next_, posterior_;
  std::size_t samples_ = 0;
};

}  // namespace contactid::stream
