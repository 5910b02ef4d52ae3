// Where a decoded change of state sits. The decoder (state_decoder.hpp) gives
// the single likeliest sequence; where two states fit the samples about a
// change about equally (a contact that begins from rest violates the old
// contact's condition by micrometres for several samples, docs/accuracy.md,
// "What the poses can tell at a boundary"), the likeliest change lands
// wherever the noise tips it, anywhere in that stretch. The posteriors say
// how the probability is spread over it, and the change that minimises the
// expected number of wrongly labelled samples is their median: the Bayes
// estimate of the change's position under absolute loss, where the
// likeliest sequence is the estimate under all-or-nothing loss.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "contactid/segment/state_decoder.hpp"

namespace contactid {

/// `path` (decode_states of `scores`) with each change of state moved, left
/// to right, to where it minimises the expected number of wrongly labelled
/// samples of the two runs it separates under `posteriors`
/// (state_posteriors of the same scores and network): between runs of a and
/// b, a change at j costs sum_{i<j} (1 - P_a(i)) + sum_{i>=j} (1 - P_b(i))
/// over them. The sequence of states stays; each run keeps at least
/// network.min_duration samples; no sample is given a state it cannot have
/// (decoder_emission -infinity). Among changes of equal cost the one
/// nearest the decoded change is kept. Throws std::invalid_argument when the
/// shapes disagree.
std::vector<std::size_t> posterior_median_boundaries(const std::vector<std::size_t>& path,
                                                     const Eigen::MatrixXd& scores,
                                                     const Eigen::MatrixXd& posteriors,
                                                     const DecoderNetwork& network);

}  // namespace contactid
