#include "contactid/stream/forward_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace contactid::stream {

ForwardFilter::ForwardFilter(DecoderNetwork network)
    : network_(std::move(network)), chain_(std::max<std::size_t>(network_.min_duration, 1)) {
  const std::size_t S = network_.states.size();
  if (S == 0 || network_.initial >= S || network_.allowed.size() != S)
    throw std::invalid_argument("ForwardFilter: the network has no states or does not match");
  alpha_.assign(S * chain_, -std::numeric_limits<double>::infinity());
  next_ = alpha_;
  posterior_.assign(S, 0.0);
  posterior_[network_.initial] = 1.0;
}

void ForwardFilter::push(std::span<const double> scores) {
  if (samples_ == 0) {
    forward_first(scores, network_, chain_, alpha_);
  } else {
    forward_next(alpha_, scores, network_, chain_, next_);
    std::swap(alpha_, next_);
  }
  double top = -std::numeric_limits<double>::infinity();
  for (double a : alpha_) top = std::max(top, a);
  if (!std::isfinite(top)) {  // nothing explains the scores: start afresh here
    forward_first(scores, network_, chain_, alpha_);
    top = -std::numeric_limits<double>::infinity();
    for (double a : alpha_) top = std::max(top, a);
  }
  ++samples_;
  const std::size_t S = network_.states.size();
  if (!std::isfinite(top)) {  // even a fresh start is impossible: report the prior
    std::fill(posterior_.begin(), posterior_.end(), 0.0);
    posterior_[network_.initial] = 1.0;
    samples_ = 0;
    return;
  }
  // Normalise: subtracting the largest log weight keeps every ratio and
  // keeps the values bounded however long the stream runs.
  double total = 0.0;
  for (std::size_t s = 0; s < S; ++s) {
    double w = 0.0;
    for (std::size_t k = 0; k < chain_; ++k) {
      double& a = alpha_[s * chain_ + k];
      a -= top;
      w += std::exp(a);
    }
    posterior_[s] = w;
    total += w;
  }
  for (double& p : posterior_) p /= total;
}

std::size_t ForwardFilter::most_likely() const {
  return static_cast<std::size_t>(std::max_element(posterior_.begin(), posterior_.end()) -
                                  posterior_.begin());
}

}  // namespace contactid::stream
