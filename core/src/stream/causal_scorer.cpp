#include "contactid/stream/causal_scorer.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "contactid/segment/fixed_prior.hpp"
#include "contactid/stream/certified_fit.hpp"

namespace contactid::stream {
namespace {

// out = A's columns `cols`, in that order, into out's storage.
void select_columns(const Eigen::MatrixXd& A, const std::vector<Eigen::Index>& cols,
                    Eigen::MatrixXd& out) {
  out.resize(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t j = 0; j < cols.size(); ++j)
    out.col(static_cast<Eigen::Index>(j)) = A.col(cols[j]);
}

}  // namespace

CausalStateScorer::CausalStateScorer(const StateModel& state, const FixedValues& fixed,
                                     const PoseNoise& noise, const ScoreSettings& settings,
                                     std::vector<std::size_t> lengths)
    : state_(state),
      columns_(state_columns(state)),
      noise_(noise),
      settings_(settings),
      unweighted_(1, 1),
      own_(state.contacts.size()),
      own_pointers_(state.contacts.size()) {
  const StateLayout layout = state_layout(state, 1);
  unknowns_ = layout.names();
  globals_ = layout.globals.size();
  locals_ = layout.locals.size();
  for (const auto& c : state.contacts)
    expected_rows_ += static_cast<std::size_t>(c.rows_per_sample());
  // As likelihood_scores: the fixed values' deviations are unknowns of every
  // window, tied to zero by prior rows (fixed_prior.hpp).
  FixedSplit split = split_fixed(unknowns_, fixed, globals_);
  fixed_cols_ = std::move(split.fixed);
  free_cols_ = std::move(split.free);
  fixed_values_ = std::move(split.fixed_values);
  prior_ = std::move(split.prior);
  const auto nfree = static_cast<Eigen::Index>(free_cols_.size());
  const Eigen::Index scored = nfree + prior_.rows();
  prior_factor_ = window::RowFactor(scored);
  if (prior_.rows() > 0) prior_factor_.add_rows(prior_, Eigen::VectorXd::Zero(prior_.rows()), {});
  unweighted_ = window::SlidingWindowQR(nfree, settings.window, false);
  if (lengths.empty())
    for (std::size_t divisor : {1, 2, 4})
      if (const std::size_t L = settings.window / divisor;
          L >= 3 && std::find(lengths.begin(), lengths.end(), L) == lengths.end())
        lengths.push_back(L);
  if (lengths.empty()) lengths.push_back(std::max<std::size_t>(settings.window, 1));
  for (std::size_t L : lengths) whitened_.emplace_back(scored, L, false);
  y_.resize(static_cast<Eigen::Index>(unknowns_.size()));
}

CausalScore CausalStateScorer::push(const PoseMatrix& pose) {
  for (std::size_t c = 0; c < own_.size(); ++c) {
    contact_sensitivity(state_.contacts[c], pose, own_[c]);
    own_pointers_[c] = &own_[c];  // here, not once: a copied scorer points at its own
  }
  return push(own_pointers_);
}

CausalScore CausalStateScorer::push(std::span<const ContactSensitivity* const> contacts) {
  const double log_kappa = std::log(settings_.outlier_scale);
  const double shrink = 1.0 - 1.0 / (settings_.outlier_scale * settings_.outlier_scale);
  const double worst_sample =
      static_cast<double>(expected_rows_) * (log_kappa - 0.5 * shrink * settings_.residual_cap);
  // The sample's rows and their derivatives in the pose, at once: the rows
  // are those build_state_system gives for this pose alone.
  assemble_pose_sensitive_rows(columns_, contacts, sens_);
  const Eigen::MatrixXd& A = sens_.rows.A;
  const Eigen::VectorXd& b_original = sens_.rows.b;
  const Eigen::Index m = A.rows();
  select_columns(A, free_cols_, A_free_);
  select_columns(A, fixed_cols_, A_fixed_);
  // noalias here and below: the same kernels and values as through the
  // temporaries Eigen would otherwise make, without their allocations.
  b_.noalias() = b_original - A_fixed_ * fixed_values_;

  // The unknowns the row covariance is evaluated at: the unweighted fit of
  // the trailing window, this sample included.
  unweighted_.push(A_free_, b_, {});
  {
    const window::WindowFit ref = certified_fit(unweighted_.current());
    for (std::size_t j = 0; j < fixed_cols_.size(); ++j)
      y_(fixed_cols_[j]) = fixed_values_(static_cast<Eigen::Index>(j));
    for (std::size_t j = 0; j < free_cols_.size(); ++j)
      y_(free_cols_[j]) = ref.x.size() ? ref.x(static_cast<Eigen::Index>(j)) : 0.0;
  }

  CausalScore out;
  if (m > 0) {
    residual_covariance_of(sens_, y_, noise_, m, J_, C_);
    if (C_.size() > 0) llt_.compute(C_);
    if (C_.size() > 0 && llt_.info() == Eigen::Success && C_.diagonal().minCoeff() > 0.0) {
      Aw_ = llt_.matrixL().solve(A);
      bw_ = llt_.matrixL().solve(b_original);
      out.usable = Aw_.allFinite() && bw_.allFinite();
    }
  }
  const Eigen::Index scored = prior_factor_.unknowns();
  if (out.usable) {
    select_columns(Aw_, fixed_cols_, Aw_fixed_);
    A_scored_.resize(m, scored);
    for (std::size_t j = 0; j < free_cols_.size(); ++j)
      A_scored_.col(static_cast<Eigen::Index>(j)) = Aw_.col(free_cols_[j]);
    if (prior_.rows() > 0) A_scored_.rightCols(prior_.rows()) = Aw_fixed_;
    b_scored_.noalias() = bw_ - Aw_fixed_ * fixed_values_;
  } else {
    Aw_.resize(0, static_cast<Eigen::Index>(unknowns_.size()));
    bw_.resize(0);
    A_scored_.resize(0, scored);
    b_scored_.resize(0);
  }
  // An unusable sample still ages the windows.
  for (auto& w : whitened_) w.push(A_scored_, b_scored_, {});
  if (!out.usable) {
    out.score = worst_sample;
    return out;
  }

  // The trailing window that explains its samples best judges the sample.
  window::WindowFit fit;
  double best_per_dof = std::numeric_limits<double>::infinity(), used = 0.0, dof = 0.0;
  for (auto& w : whitened_) {
    const window::RowFactor* factor = &w.current();
    if (prior_.rows() > 0) {
      with_prior_ = *factor;
      with_prior_.merge(prior_factor_);
      factor = &with_prior_;
    }
    window::WindowFit f = certified_fit(*factor);
    const double u = static_cast<double>(factor->rows());
    const double d = u - static_cast<double>(f.rank);
    if (!(d > 0.0) || !(f.chi2 / d < best_per_dof)) continue;
    best_per_dof = f.chi2 / d;
    fit = std::move(f);
    used = u;
    dof = d;
  }
  if (!std::isfinite(best_per_dof)) {  // no window has a degree of freedom yet
    out.score = worst_sample;
    return out;
  }
  const double inflation = used / dof;
  if (fit.x.size())
    e_.noalias() = b_scored_ - A_scored_ * fit.x;
  else
    e_ = b_scored_;
  out.within_cap = true;
  for (Eigen::Index r = 0; r < m; ++r) {
    const double e2 = e_(r) * e_(r) * inflation;
    out.within_cap = out.within_cap && e2 < settings_.residual_cap;
    out.score += log_kappa - 0.5 * shrink * std::min(e2, settings_.residual_cap);
  }
  return out;
}

}  // namespace contactid::stream
