#include "contactid/segment/state_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "contactid/parallel/parallel_for.hpp"

namespace contactid {
namespace {

constexpr double kImpossible = -std::numeric_limits<double>::infinity();
// Samples per thread below which the posteriors stay on one: a thread's
// start costs about what a few hundred samples' marginals do.
constexpr std::size_t kPosteriorSamplesPerThread = 2048;

// log(exp(a) + exp(b)) without overflow; -inf is the identity.
double log_add(double a, double b) {
  if (a == kImpossible) return b;
  if (b == kImpossible) return a;
  const double hi = std::max(a, b);
  return hi + std::log1p(std::exp(std::min(a, b) - hi));
}

double score_of(const Eigen::MatrixXd& scores, Eigen::Index i, std::size_t s,
                const DecoderNetwork& network) {
  return decoder_emission(scores(i, static_cast<Eigen::Index>(s)), network, s);
}

// `caller` names the public function in the message: the one the user called.
void check_shapes(const Eigen::MatrixXd& scores, const DecoderNetwork& network,
                  const char* caller) {
  const std::size_t S = network.states.size();
  if (static_cast<std::size_t>(scores.cols()) != S || network.allowed.size() != S ||
      (!network.may_lift_off.empty() && network.may_lift_off.size() != S) ||
      !(network.lift_off_cost >= 0.0) || network.initial >= S || S == 0 ||
      S > std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument(std::string(caller) + ": scores and network do not match");
}

}  // namespace

double decoder_emission(double score, const DecoderNetwork& network, std::size_t s) {
  const double own = std::isnan(score) ? kImpossible : score;
  // NaN stays impossible: the state cannot be evaluated there at all, which
  // a lost contact does not change.
  if (own == kImpossible || network.may_lift_off.empty() || !network.may_lift_off[s] ||
      network.lift_off_cost == std::numeric_limits<double>::infinity())
    return own;
  return log_add(own, -network.lift_off_cost);
}

void forward_first(std::span<const double> scores, const DecoderNetwork& network, std::size_t chain,
                   std::span<double> alpha) {
  const std::size_t S = network.states.size(), m = chain;
  auto at = [m](std::size_t s, std::size_t k) { return s * m + k; };
  std::fill(alpha.begin(), alpha.end(), kImpossible);
  for (std::size_t s = 0; s < S; ++s)
    alpha[at(s, 0)] = decoder_emission(scores[s], network, s) -
                      (s == network.initial ? 0.0 : network.initial_cost);
}

void forward_next(std::span<const double> previous, std::span<const double> scores,
                  const DecoderNetwork& network, std::size_t chain, std::span<double> alpha) {
  const std::size_t S = network.states.size(), m = chain;
  auto at = [m](std::size_t s, std::size_t k) { return s * m + k; };
  const double* a = previous.data();
  double* here = alpha.data();
  for (std::size_t s = 0; s < S; ++s) {
    const double own = decoder_emission(scores[s], network, s);
    double enter = m == 1 ? a[at(s, 0)] : kImpossible;
    for (std::size_t p = 0; p < S; ++p)
      if (p != s && network.allowed[p][s])
        enter = log_add(enter, a[at(p, m - 1)] - network.switch_cost);
    here[at(s, 0)] = enter + own;
    for (std::size_t k = 1; k + 1 < m; ++k) here[at(s, k)] = a[at(s, k - 1)] + own;
    if (m >= 2) here[at(s, m - 1)] = log_add(a[at(s, m - 1)], a[at(s, m - 2)]) + own;
  }
}

Eigen::MatrixXd state_posteriors(const Eigen::MatrixXd& scores, const DecoderNetwork& network,
                                 std::size_t max_stored, unsigned threads) {
  const std::size_t S = network.states.size();
  const auto n = static_cast<std::size_t>(scores.rows());
  if (n == 0) return {};
  check_shapes(scores, network, "state_posteriors");
  const std::size_t m = std::clamp<std::size_t>(network.min_duration, 1, n);
  auto at = [m](std::size_t s, std::size_t k) { return s * m + k; };
  const std::size_t X = S * m;
  // alpha at sample i: log of the summed weight of the valid prefixes ending
  // in each sub-state at i, the emission of i included; beta: of the valid
  // suffixes after i. The marginals at i read both, so alpha is needed
  // backwards, sample by sample. Kept for every sample that is n X values:
  // 80 MB for 10 s at 1 kHz with a 0.2 s minimum run (X = 5 x 200), 4.8 GB
  // for 10 minutes. Beyond max_stored values, alpha is kept only at every
  // B-th sample (the checkpoints) and each block of B is computed again from
  // its checkpoint when the backward pass reaches it: about 2 sqrt(n) X
  // values for one more forward pass, and the same values to the bit (the
  // same recursion from the same inputs).
  //
  // On several threads the blocks' marginals, most of the work (an exp per
  // sub-state and sample), are taken in parallel: beta is first carried
  // back over the whole log once, beside the forward pass, and kept at each
  // block's last sample, so that every block starts from its own. Again the
  // same recursions from the same inputs: the same values to the bit.
  const std::size_t workers =
      std::min<std::size_t>(resolve_threads(threads), n / kPosteriorSamplesPerThread);
  const auto root = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  const std::size_t block =
      n * X <= max_stored && workers <= 1 ? n : std::max<std::size_t>(root, 1);
  const std::size_t blocks = (n + block - 1) / block;
  auto first_of = [&](std::size_t b) { return b * block; };
  auto last_of = [&](std::size_t b) { return std::min(n, first_of(b) + block) - 1; };
  auto row_of = [&](std::size_t i, std::vector<double>& row) {
    row.resize(S);
    for (std::size_t s = 0; s < S; ++s)
      row[s] = scores(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s));
    return std::span<const double>(row);
  };
  // alpha of a block's samples into `alpha`, from its checkpoint.
  std::vector<double> checkpoint(blocks * X);
  auto forward_block = [&](std::size_t b, std::vector<double>& alpha, std::vector<double>& row) {
    alpha.resize(block * X);
    std::copy_n(&checkpoint[b * X], X, alpha.begin());
    for (std::size_t i = first_of(b) + 1; i <= last_of(b); ++i)
      forward_next(std::span<const double>(&alpha[(i - 1 - first_of(b)) * X], X), row_of(i, row),
                   network, m, std::span<double>(&alpha[(i - first_of(b)) * X], X));
  };
  // beta at i from beta at i + 1.
  auto backward_step = [&](std::size_t i, const std::vector<double>& beta,
                           std::vector<double>& before) {
    const auto ii = static_cast<Eigen::Index>(i + 1);
    for (std::size_t s = 0; s < S; ++s) {
      const double next_own = score_of(scores, ii, s, network);
      for (std::size_t k = 0; k + 1 < m; ++k) before[at(s, k)] = next_own + beta[at(s, k + 1)];
      double last = next_own + beta[at(s, m - 1)];  // staying
      for (std::size_t q = 0; q < S; ++q)
        if (q != s && network.allowed[s][q])
          last = log_add(last,
                         score_of(scores, ii, q, network) - network.switch_cost + beta[at(q, 0)]);
      before[at(s, m - 1)] = last;
    }
  };
  Eigen::MatrixXd out =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(S));
  auto take_marginals = [&](std::size_t i, const double* a, const std::vector<double>& beta,
                            std::vector<double>& weight) {
    weight.resize(S);
    double total = kImpossible;
    for (std::size_t s = 0; s < S; ++s) {
      // log of the sum over the chain's m sub-states, shifted by their
      // largest term: one exp per sub-state and one log per state, where a
      // log_add per sub-state took an exp and a log1p each (m is 200 for a
      // 0.2 s minimum run at 1 kHz, and this was most of the posteriors' time).
      double hi = kImpossible;
      for (std::size_t k = 0; k < m; ++k) hi = std::max(hi, a[at(s, k)] + beta[at(s, k)]);
      if (hi == kImpossible) {
        weight[s] = kImpossible;
        continue;
      }
      double sum = 0.0;
      for (std::size_t k = 0; k < m; ++k) sum += std::exp(a[at(s, k)] + beta[at(s, k)] - hi);
      weight[s] = hi + std::log(sum);
      total = log_add(total, weight[s]);
    }
    if (total == kImpossible) return;  // no valid sequence at all
    for (std::size_t s = 0; s < S; ++s)
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(s)) = std::exp(weight[s] - total);
  };
  // The marginals of block b's samples, last to first, from beta at its
  // last sample; leaves beta at its first.
  auto block_marginals = [&](std::size_t b, std::vector<double>& beta, std::vector<double>& alpha,
                             std::vector<double>& before, std::vector<double>& weight) {
    before.resize(X);
    for (std::size_t i = last_of(b) + 1; i-- > first_of(b);) {
      if (i < last_of(b)) {
        backward_step(i, beta, before);
        std::swap(beta, before);
      }
      take_marginals(i, &alpha[(i - first_of(b)) * X], beta, weight);
    }
  };
  // A sequence ends at the end of a chain: its last run lasts min_duration.
  std::vector<double> terminal(X, kImpossible);
  for (std::size_t s = 0; s < S; ++s) terminal[at(s, m - 1)] = 0.0;

  std::vector<double> row;
  forward_first(row_of(0, row), network, m, std::span<double>(checkpoint.data(), X));
  // The forward checkpoints (and with them, on one thread, nothing else
  // yet); on several, beta at every block's last sample beside them.
  std::vector<double> beta_end(workers > 1 ? blocks * X : 0);
  parallel_for(workers > 1 ? 2 : 1, static_cast<unsigned>(workers), [&](std::size_t task) {
    std::vector<double> local_row, here(checkpoint.begin(), checkpoint.begin() + X), next(X);
    if (task == 0) {
      if (blocks == 1) return;  // the block's own forward pass is all of it
      for (std::size_t i = 1; i < n; ++i) {
        forward_next(here, row_of(i, local_row), network, m, next);
        std::swap(here, next);
        if (i % block == 0) std::copy(here.begin(), here.end(), &checkpoint[(i / block) * X]);
      }
      return;
    }
    std::vector<double> beta = terminal, before(X);
    for (std::size_t b = blocks; b-- > 0;) {
      std::copy(beta.begin(), beta.end(), &beta_end[b * X]);
      for (std::size_t i = last_of(b); i-- > first_of(b) && b > 0;) {
        backward_step(i, beta, before);
        std::swap(beta, before);
      }
      if (b > 0) {  // to the last sample of the block before
        backward_step(first_of(b) - 1, beta, before);
        std::swap(beta, before);
      }
    }
  });
  if (workers > 1) {
    parallel_for(blocks, static_cast<unsigned>(workers), [&](std::size_t b) {
      std::vector<double> alpha, local_row, before, weight;
      std::vector<double> beta(&beta_end[b * X], &beta_end[b * X] + X);
      forward_block(b, alpha, local_row);
      block_marginals(b, beta, alpha, before, weight);
    });
    return out;
  }
  std::vector<double> alpha, beta = terminal, before, weight;
  for (std::size_t b = blocks; b-- > 0;) {
    forward_block(b, alpha, row);
    block_marginals(b, beta, alpha, before, weight);
    if (b > 0) {
      backward_step(first_of(b) - 1, beta, before);
      std::swap(beta, before);
    }
  }
  return out;
}

std::vector<std::size_t> decode_states(const Eigen::MatrixXd& scores,
                                       const DecoderNetwork& network) {
  const std::size_t S = network.states.size();
  const auto n = static_cast<std::size_t>(scores.rows());
  if (n == 0) return {};
  check_shapes(scores, network, "decode_states");
  // Chain of m sub-states per state: k = 0 entered by a change, k = m - 1 the
  // only one that may stay or change.
  const std::size_t m = std::clamp<std::size_t>(network.min_duration, 1, n);
  auto at = [m](std::size_t s, std::size_t k) { return s * m + k; };

  std::vector<double> value(S * m, kImpossible), next(S * m);
  for (std::size_t s = 0; s < S; ++s)
    value[at(s, 0)] =
        score_of(scores, 0, s, network) - (s == network.initial ? 0.0 : network.initial_cost);
  // entered_from[i*S + s]: the state whose chain end led into (s, 0) at i (s: stayed, m == 1).
  // stayed[i*S + s]: (s, m - 1) at i came from (s, m - 1) rather than (s, m - 2).
  std::vector<std::uint16_t> entered_from(n * S);
  std::vector<unsigned char> stayed(n * S, 0);
  for (std::size_t i = 1; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t s = 0; s < S; ++s) {
      double best = kImpossible;
      std::size_t from = s;
      if (m == 1) best = value[at(s, 0)];
      for (std::size_t p = 0; p < S; ++p) {
        if (p == s || !network.allowed[p][s]) continue;
        const double v = value[at(p, m - 1)] - network.switch_cost;
        if (v > best) {
          best = v;
          from = p;
        }
      }
      const double own = score_of(scores, ii, s, network);
      next[at(s, 0)] = best + own;
      entered_from[i * S + s] = static_cast<std::uint16_t>(from);
      for (std::size_t k = 1; k + 1 < m; ++k) next[at(s, k)] = value[at(s, k - 1)] + own;
      if (m >= 2) {
        const double stay = value[at(s, m - 1)], advance = value[at(s, m - 2)];
        stayed[i * S + s] = stay >= advance;
        next[at(s, m - 1)] = std::max(stay, advance) + own;
      }
    }
    std::swap(value, next);
  }

  std::size_t s = 0;
  for (std::size_t c = 1; c < S; ++c)
    if (value[at(c, m - 1)] > value[at(s, m - 1)]) s = c;
  std::size_t k = m - 1;
  std::vector<std::size_t> out(n);
  for (std::size_t i = n - 1; i > 0; --i) {
    out[i] = s;
    if (k == 0) {
      s = entered_from[i * S + s];
      k = m - 1;
    } else if (k + 1 < m || !stayed[i * S + s]) {
      --k;
    }
  }
  out[0] = s;
  return out;
}

}  // namespace contactid
