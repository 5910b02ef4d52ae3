#include "contactid/segment/onset_placement.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "contactid/segment/exact_scores.hpp"
#include "contactid/task/sample_durations.hpp"

namespace contactid {
namespace {

constexpr Eigen::Index kTerms = 3;       // c0, c2, c3
constexpr int kCandidatesPerSample = 4;  // onsets a quarter sample apart
constexpr std::size_t kMaxCandidates = 400;
constexpr double kMinEvidence = 25.0;   // sum of squares, in noise variances
constexpr double kMaxMeanSquare = 3.0;  // of the hinge fit, in noise variances
constexpr double kCap = 30.0;           // noise stds
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t state_index(const DecoderNetwork& network, const std::string& name) {
  return static_cast<std::size_t>(std::find(network.states.begin(), network.states.end(), name) -
                                  network.states.begin());
}

bool every_contact_exact(const StateModel& state) {
  if (state.contacts.empty()) return false;
  for (const BoundContact& c : state.contacts)
    if (c.descriptor().exact_residual_count == 0) return false;
  return true;
}

// [begin, end) of the run of labels[i]'s value around i.
std::pair<std::size_t, std::size_t> run_around(const std::vector<std::string>& labels,
                                               std::size_t i) {
  std::size_t b = i, e = i + 1;
  while (b > 0 && labels[b - 1] == labels[i]) --b;
  while (e < labels.size() && labels[e] == labels[i]) ++e;
  return {b, e};
}

// Least squares of each column of E on X = [1, tau^2, tau^3] with the two
// growth coefficients of one sign, so that the failure grows with tau and
// cannot dip first: unconstrained, c2 tau^2 + c3 tau^3 of opposite signs
// bent itself to a contact's own small offsets (the compliance's few
// micrometres) and put the onset 0.2 s late. Where the free fit breaks the
// sign, the optimum is on the boundary: one of the two terms alone.
double monotone_hinge_sum_of_squares(const Eigen::MatrixXd& X, const Eigen::MatrixXd& E) {
  // Rank-revealing: an onset past every sample leaves only c0.
  const auto fit = [&](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    Eigen::MatrixXd coefficients = qr.solve(B);
    return std::pair{coefficients, (B - A * coefficients).colwise().squaredNorm().eval()};
  };
  const auto [full, full_ss] = fit(X, E);
  Eigen::MatrixXd square(X.rows(), 2), cube(X.rows(), 2);
  square << X.col(0), X.col(1);
  cube << X.col(0), X.col(2);
  double total = 0.0;
  for (Eigen::Index c = 0; c < E.cols(); ++c) {
    if (full(1, c) * full(2, c) >= 0.0) {
      total += full_ss(c);
      continue;
    }
    total += std::min(fit(square, E.col(c)).second(0), fit(cube, E.col(c)).second(0));
  }
  return total;
}

}  // namespace

OnsetFit fit_onset(std::span<const double> t, const Eigen::MatrixXd& e,
                   std::span<const double> candidates, OnsetSide side) {
  if (static_cast<Eigen::Index>(t.size()) != e.rows())
    throw std::invalid_argument("fit_onset: " + std::to_string(t.size()) + " times but " +
                                std::to_string(e.rows()) + " residual rows");
  std::vector<Eigen::Index> usable;
  for (Eigen::Index i = 0; i < e.rows(); ++i)
    if (e.row(i).allFinite() && std::isfinite(t[static_cast<std::size_t>(i)])) usable.push_back(i);
  OnsetFit best;
  const auto n = static_cast<Eigen::Index>(usable.size());
  if (n < kTerms + 2 || candidates.empty()) return best;
  Eigen::MatrixXd E(n, e.cols());
  double lo = t[static_cast<std::size_t>(usable.front())], hi = lo;
  for (Eigen::Index r = 0; r < n; ++r) {
    E.row(r) = e.row(usable[static_cast<std::size_t>(r)]);
    const double ti = t[static_cast<std::size_t>(usable[static_cast<std::size_t>(r)])];
    lo = std::min(lo, ti);
    hi = std::max(hi, ti);
  }
  // tau in units of the span keeps the columns of X of one order.
  const double unit = hi > lo ? hi - lo : 1.0;
  best.without_onset = (E.rowwise() - E.colwise().mean()).squaredNorm();
  Eigen::MatrixXd X(n, kTerms);
  for (const double t0 : candidates) {
    for (Eigen::Index r = 0; r < n; ++r) {
      const double ti = t[static_cast<std::size_t>(usable[static_cast<std::size_t>(r)])];
      const double tau = std::max(0.0, side == OnsetSide::leaving ? ti - t0 : t0 - ti) / unit;
      X(r, 0) = 1.0;
      X(r, 1) = tau * tau;
      X(r, 2) = tau * tau * tau;
    }
    const double ss = monotone_hinge_sum_of_squares(X, E);
    best.sums_of_squares.push_back(ss);
    if (!best.found || ss < best.sum_of_squares) {
      best.found = true;
      best.onset = t0;
      best.sum_of_squares = ss;
    }
  }
  return best;
}

std::vector<std::string> place_onsets(const std::vector<std::string>& labels,
                                      std::span<const PoseMatrix> poses,
                                      const std::vector<StateModel>& states,
                                      const DecoderNetwork& network,
                                      const EstimationResult& estimate, const PoseNoise& noise,
                                      const ScoreSettings& scores, const OnsetSettings& settings,
                                      std::size_t* moved) {
  if (labels.size() != poses.size())
    throw std::invalid_argument("place_onsets: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(poses.size()) + " poses");
  std::vector<std::string> out = labels;
  if (moved) *moved = 0;
  const double period = median_step(poses).value_or(0.0);
  if (!(settings.reach_seconds > 0.0) || !(period > 0.0)) return out;
  const auto reach =
      static_cast<std::size_t>(std::max(1.0, std::round(settings.reach_seconds / period)));
  const std::size_t min_run = std::max<std::size_t>(network.min_duration, 1);

  for (std::size_t i = 1; i < out.size(); ++i) {
    if (out[i] == out[i - 1]) continue;
    const std::size_t a = state_index(network, out[i - 1]), b = state_index(network, out[i]);
    if (a >= states.size() || b >= states.size()) continue;
    // Only a contact's start, free -> contact. Where the peg leaves c23 the
    // same fit (OnsetSide::leaving) placed the change later than the
    // decoder, not earlier (docs/accuracy.md, "Where a contact begins"): the
    // first of the free motion is a lift along the hole's wall, which c3
    // allows, so of the two conditions only c2's fails, and only by the lift
    // times the tilt's tangent.
    if (!states[a].contacts.empty() || states[b].contacts.empty()) continue;
    const StateModel& contact = states[b];
    if (!every_contact_exact(contact)) continue;
    // Values only: their error is one offset over these few samples, c0,
    // not noise of every sample's own, as the scores count it.
    FixedValues values = exact_parameter_values(contact, estimate);
    values.covariance.clear();
    if (values.values.size() != contact.exact_parameters().size()) continue;

    const std::size_t before_begin = run_around(out, i - 1).first;
    const std::size_t after_end = run_around(out, i).second;
    // The change may go to j in [first, last] (the samples before j keep the
    // earlier state): mostly into the contact, where the decoder is late.
    // The fit reads twice as far into the contact and the reach into the
    // free motion.
    const std::size_t early = reach / 2, late = reach;
    const std::size_t first =
        std::max({before_begin + min_run, i > early ? i - early : 0, std::size_t{1}});
    const std::size_t last = std::min(after_end >= min_run ? after_end - min_run : 0, i + late);
    if (first > last) continue;
    const std::size_t from = std::max(before_begin, i > reach ? i - reach : 0);
    const std::size_t to = std::min(after_end, i + 2 * reach);

    const ExactConditionScorer scorer(contact, values, noise, scores);
    std::vector<double> t(to - from);
    Eigen::MatrixXd e(static_cast<Eigen::Index>(to - from), scorer.residuals());
    Eigen::VectorXd row;
    const auto row_of = [&](std::size_t k) { return static_cast<Eigen::Index>(k - from); };
    for (std::size_t k = from; k < to; ++k) {
      t[k - from] = poses[k].t;
      if (scorer.whitened(poses[k], row))
        e.row(row_of(k)) = row.transpose();
      else
        e.row(row_of(k)).setConstant(kNaN);
    }
    // The free motion only as far as the contact fails by kCap: further on
    // the polynomial no longer describes it.
    bool beyond = false;
    const auto cap = [&](std::size_t k) {
      beyond =
          beyond || (e.row(row_of(k)).allFinite() && e.row(row_of(k)).cwiseAbs().maxCoeff() > kCap);
      if (beyond) e.row(row_of(k)).setConstant(kNaN);
    };
    for (std::size_t k = i; k-- > from;) cap(k);

    // A quarter sample apart at low rates; at high ones a sample's place is
    // finer than the labels need, so at most ~kMaxCandidates in all.
    const int per_sample =
        early + late <= kMaxCandidates / kCandidatesPerSample ? kCandidatesPerSample : 1;
    std::vector<double> candidates;
    for (std::size_t j = first; j <= last; ++j)
      for (int q = 0; q < per_sample; ++q)
        candidates.push_back(poses[j].t - q * (poses[j].t - poses[j - 1].t) / per_sample);
    const OnsetFit fit = fit_onset(t, e, candidates, OnsetSide::reaching);
    if (!fit.found) continue;
    // The onset must rest on the free motion itself: its growth must explain
    // what c0 alone cannot, by kMinEvidence. Without the approach (beyond the
    // cap, or screened out as outliers) the hinge only bends to the contact's
    // own small structure, which gains a few units.
    if (fit.without_onset - fit.sum_of_squares < kMinEvidence) continue;
    // The hinge must explain the samples: where the contact does not hold
    // to about its noise at the current estimates (a tilt search's wrong
    // cell), no onset read from it can be trusted.
    std::size_t fitted = 0;
    for (Eigen::Index r = 0; r < e.rows(); ++r)
      fitted += e.row(r).allFinite() ? static_cast<std::size_t>(e.cols()) : 0;
    if (fit.sum_of_squares > kMaxMeanSquare * static_cast<double>(fitted)) continue;
    std::size_t j = first;
    while (j < last && poses[j].t < fit.onset) ++j;
    if (j == i) continue;
    // The samples between the decoded change and the onset change sides.
    const std::string earlier = out[i - 1], later = out[i];
    for (std::size_t k = std::min(i, j); k < std::max(i, j); ++k) out[k] = j < i ? later : earlier;
    if (moved) ++*moved;
    i = std::max(i, j);
  }
  return out;
}

}  // namespace contactid
