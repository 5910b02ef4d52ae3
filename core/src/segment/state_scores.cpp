#include "contactid/segment/state_scores.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "chi2_acceptance.hpp"
#include "contactid/segment/fixed_prior.hpp"
#include "contactid/segment/state_rows.hpp"
#include "contactid/solve/solve.hpp"
#include "window_fits.hpp"

namespace contactid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t expected_rows(const StateModel& state) {
  std::size_t rows = 0;
  for (const auto& c : state.contacts) rows += static_cast<std::size_t>(c.rows_per_sample());
  return rows;
}

using Columns = FixedSplit;

Eigen::MatrixXd columns_of(const Eigen::MatrixXd& A, const std::vector<Eigen::Index>& cols) {
  Eigen::MatrixXd out(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t j = 0; j < cols.size(); ++j)
    out.col(static_cast<Eigen::Index>(j)) = A.col(cols[j]);
  return out;
}

// The window starts that are fitted: 0, s, 2s, ... below the last start,
// and the last, so that with s <= W every sample lies in a fitted window.
// With s = 1 these are all the starts, and index k is start k.
class FittedStarts {
 public:
  FittedStarts(std::size_t last, std::size_t stride) : stride_(stride) {
    for (std::size_t j = 0; j < last; j += stride) first_.push_back(j);
    first_.push_back(last);
  }

  std::size_t size() const { return first_.size(); }
  std::size_t operator[](std::size_t k) const { return first_[k]; }
  const std::vector<std::size_t>& all() const { return first_; }

  /// Index of the first fitted start at or after `start` (start <= last).
  std::size_t first_at_or_after(std::size_t start) const {
    return std::min((start + stride_ - 1) / stride_, first_.size() - 1);
  }

  /// Index of the fitted start nearest `start` among those in [lo, hi], an
  /// interval that holds `start` and at least one fitted start; ties go to
  /// the earlier start.
  std::size_t nearest(std::size_t start, std::size_t lo, std::size_t hi) const {
    const std::size_t up = first_at_or_after(start);
    if (first_[up] == start) return up;
    const std::size_t down = up - 1;  // first_[0] = 0 <= start, so up > 0 here
    if (first_[down] < lo) return up;
    if (first_[up] > hi) return down;
    return first_[up] - start < start - first_[down] ? up : down;
  }

 private:
  std::size_t stride_;
  std::vector<std::size_t> first_;
};

FittedStarts fitted_starts(std::size_t n, const ScoreSettings& settings) {
  const std::size_t W = std::min(settings.window, n);
  return FittedStarts(n - W, std::clamp<std::size_t>(settings.window_stride, 1, W));
}

// ReferenceFits of the rows whose free columns are A_free and fixed ones
// A_fixed.
ReferenceFits compute_reference(const Eigen::Ref<const Eigen::MatrixXd>& A_free,
                                const Eigen::VectorXd& b, const Eigen::MatrixXd& A_fixed,
                                std::span<const Eigen::Index> offset, const Columns& cols,
                                const FittedStarts& starts, std::size_t W) {
  ReferenceFits out;
  out.samples = offset.size() - 1;
  out.fixed_columns = cols.fixed;
  out.starts = starts.all();
  out.window = W;
  Eigen::MatrixXd B(b.size(), 1 + A_fixed.cols());
  B.col(0) = b;
  B.rightCols(A_fixed.cols()) = A_fixed;
  out.solutions.reserve(starts.size());
  for (const std::size_t start : starts.all()) {
    const Eigen::Index r0 = offset[start], m = offset[start + W] - r0;
    out.solutions.push_back(window::basic_solutions(A_free.middleRows(r0, m), B.middleRows(r0, m)));
  }
  return out;
}

bool holds_fits_of(const ReferenceFits& reference, std::size_t samples, const Columns& cols,
                   const FittedStarts& starts, std::size_t W) {
  return reference.samples == samples && reference.window == W &&
         reference.fixed_columns == cols.fixed && reference.starts == starts.all();
}

StateScores empty_scores(std::size_t n) {
  StateScores out;
  out.score.assign(n, 0.0);
  out.windows.r2.assign(n, kNaN);
  out.windows.condition.assign(n, kNaN);
  out.windows.residual_std.assign(n, kNaN);
  out.windows.accepted.assign(n, 0);
  return out;
}

}  // namespace

std::size_t aligned_window_start(std::size_t i, std::size_t n, std::size_t window,
                                 WindowAlignment alignment) {
  long first = static_cast<long>(i);
  if (alignment == WindowAlignment::centered) first -= static_cast<long>(window / 2);
  if (alignment == WindowAlignment::trailing) first -= static_cast<long>(window) - 1;
  return static_cast<std::size_t>(std::clamp<long>(first, 0, static_cast<long>(n - window)));
}

namespace {

// One sample's rows with their pose derivatives (pose_sensitive_rows), the
// contacts' buffers kept from sample to sample: no allocation once their
// sizes are known.
class SensitiveRowsAt {
 public:
  explicit SensitiveRowsAt(const StateModel& state)
      : state_(state), columns_(state_columns(state)), sensitivities_(state.contacts.size()) {
    for (const ContactSensitivity& c : sensitivities_) of_.push_back(&c);
  }
  SensitiveRowsAt(const SensitiveRowsAt&) = delete;  // of_ points into sensitivities_
  SensitiveRowsAt& operator=(const SensitiveRowsAt&) = delete;

  void operator()(const PoseMatrix& pose, PoseSensitiveRows& out) {
    for (std::size_t c = 0; c < state_.contacts.size(); ++c)
      contact_sensitivity(state_.contacts[c], pose, sensitivities_[c]);
    assemble_pose_sensitive_rows(columns_, of_, out);
  }

 private:
  const StateModel& state_;
  StateColumns columns_;
  std::vector<ContactSensitivity> sensitivities_;
  std::vector<const ContactSensitivity*> of_;
};

}  // namespace

PoseRowsForScoring pose_rows_for_scoring(const StateModel& state,
                                         std::span<const PoseMatrix> poses) {
  PoseRowsForScoring out;
  out.rows = state_rows(state, poses);
  out.sensitive.resize(poses.size());
  SensitiveRowsAt sensitive_rows(state);
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (out.rows.rows_of(i) > 0)  // as likelihood_scores: not evaluated
      sensitive_rows(poses[i], out.sensitive[i]);
  return out;
}

ReferenceFits reference_fits(const StateRows& rows, const FixedValues& fixed,
                             const ScoreSettings& settings) {
  const std::size_t n = rows.samples();
  if (n == 0) return {};
  const Columns cols = split_fixed(rows.unknowns, fixed, rows.unknowns.size());
  return compute_reference(columns_of(rows.A, cols.free), rows.b, columns_of(rows.A, cols.fixed),
                           rows.offset, cols, fitted_starts(n, settings),
                           std::min(settings.window, n));
}

std::size_t pose_rows_bytes(const StateModel& state, std::size_t samples) {
  const auto rows = expected_rows(state);
  const auto values = static_cast<std::size_t>(state_columns(state).unknown_count) + 1;
  // Doubles: A and b in the state's rows, in the sample's own and in their
  // six pose derivatives; then each of the sample's 14 blocks' heap header.
  constexpr std::size_t kBlockOverhead = 32;
  return samples * (sizeof(PoseSensitiveRows) + 8 * rows * values * 8 + 14 * kBlockOverhead);
}

StateScores likelihood_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                              const FixedValues& fixed, const PoseNoise& noise,
                              const ScoreSettings& settings, const PoseRowsForScoring* precomputed,
                              ReferenceFits* reference) {
  if (precomputed && (precomputed->sensitive.size() != poses.size() ||
                      precomputed->rows.samples() != poses.size()))
    throw std::invalid_argument("likelihood_scores: precomputed rows of other poses");
  const std::size_t n = poses.size();
  StateScores out = empty_scores(n);
  const double log_kappa = std::log(settings.outlier_scale);
  const double shrink = 1.0 - 1.0 / (settings.outlier_scale * settings.outlier_scale);
  const double worst_row = log_kappa - 0.5 * shrink * settings.residual_cap;
  const double worst_sample = static_cast<double>(expected_rows(state)) * worst_row;
  if (n == 0) return out;
  const std::size_t W = std::min(settings.window, n);
  const FittedStarts starts = fitted_starts(n, settings);
  // The fitted window that stands for the window `alignment` puts on sample
  // i: the fitted start nearest the aligned one among those containing i.
  auto fitted_window_of = [&](std::size_t i, WindowAlignment alignment) {
    const std::size_t lo = i + 1 >= W ? i + 1 - W : 0, hi = std::min(i, n - W);
    return starts.nearest(aligned_window_start(i, n, W, alignment), lo, hi);
  };

  // Over a long log the state's rows are the largest thing here: A is held
  // once, in A_ext (free columns, then the fixed ones where they get a
  // prior), and once whitened.
  StateRows own_rows;
  if (!precomputed) own_rows = state_rows(state, poses);
  const StateRows& rows = precomputed ? precomputed->rows : own_rows;
  const Columns cols = split_fixed(rows.unknowns, fixed, rows.unknowns.size());
  Eigen::MatrixXd A_fixed = columns_of(rows.A, cols.fixed);
  const Eigen::VectorXd b = rows.b - A_fixed * cols.fixed_values;
  const auto nf = static_cast<Eigen::Index>(cols.fixed.size());
  const auto free_count = static_cast<Eigen::Index>(cols.free.size());
  Eigen::MatrixXd A_ext(rows.A.rows(), free_count + nf);
  A_ext.leftCols(free_count) = columns_of(rows.A, cols.free);
  own_rows.A.resize(0, 0);  // not needed any more: A_ext has it
  auto full_unknowns = [&](const Eigen::VectorXd& x_free, Eigen::VectorXd& y) {
    y.resize(static_cast<Eigen::Index>(rows.unknowns.size()));
    for (std::size_t j = 0; j < cols.fixed.size(); ++j)
      y(cols.fixed[j]) = cols.fixed_values(static_cast<Eigen::Index>(j));
    for (std::size_t j = 0; j < cols.free.size(); ++j)
      y(cols.free[j]) = x_free.size() ? x_free(static_cast<Eigen::Index>(j)) : 0.0;
  };

  // Unweighted fits give the unknowns at which each sample's row covariance
  // is evaluated (the covariance depends on them only through lever arms).
  // These stay each window's own (from scratch, whatever
  // incremental_windows says): unweighted, with every unknown free, windows
  // reach condition numbers far beyond 1e5, where no double-precision
  // solver pins the estimate down, and the moving window's, as good, moved
  // the scores by up to 5e-5 relative (docs/performance.md).
  // Their factorisations depend on which unknowns are fixed, not on the
  // values (ReferenceFits): computed once, each call only combines them.
  const std::vector<std::size_t>& fitted = starts.all();
  const Eigen::MatrixXd no_prior;
  ReferenceFits own_reference;
  const ReferenceFits* basis = reference;
  if (!reference || !holds_fits_of(*reference, n, cols, starts, W)) {
    own_reference = compute_reference(A_ext.leftCols(free_count), rows.b, A_fixed, rows.offset,
                                      cols, starts, W);
    if (reference) {
      *reference = std::move(own_reference);
    } else {
      basis = &own_reference;
    }
  }
  std::vector<Eigen::VectorXd> unweighted_fit(starts.size());
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const Eigen::MatrixXd& X = basis->solutions[k];
    unweighted_fit[k] = X.col(0) - X.rightCols(nf) * cols.fixed_values;
  }

  // The fixed values may move within their uncertainty: their deviations
  // are unknowns of every window too, tied to zero by the prior rows
  // (fixed_prior.hpp).
  const Eigen::MatrixXd& prior = cols.prior;
  const Eigen::Index np = prior.rows();
  if (np > 0)
    A_ext.rightCols(np) = A_fixed;
  else
    A_ext.conservativeResize(Eigen::NoChange, free_count);
  A_fixed.resize(0, 0);
  Eigen::MatrixXd Aw = A_ext;
  Eigen::VectorXd bw = b;
  std::vector<unsigned char> usable(n, 0);
  std::vector<Eigen::Index> usable_rows(n + 1, 0);  // prefix sums
  // residual_covariance's values, its buffers kept from sample to sample
  // (Aw and bw hold A_ext and b already: each sample's rows are whitened in
  // place, the arithmetic of solve() without its temporary).
  SensitiveRowsAt sensitive_rows(state);
  PoseSensitiveRows sensitive;
  Eigen::MatrixXd J, C;
  Eigen::VectorXd y;
  Eigen::LLT<Eigen::MatrixXd> llt;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index r0 = rows.offset[i], m = rows.rows_of(i);
    bool ok = m > 0;
    if (ok) {
      full_unknowns(unweighted_fit[fitted_window_of(i, WindowAlignment::centered)], y);
      if (!precomputed) sensitive_rows(poses[i], sensitive);
      residual_covariance_of(precomputed ? precomputed->sensitive[i] : sensitive, y, noise, m, J,
                             C);
      if (C.size() > 0) llt.compute(C);
      ok = C.size() > 0 && llt.info() == Eigen::Success && C.diagonal().minCoeff() > 0.0;
      if (ok) {
        // A state with every unknown fixed has no columns: nothing to whiten.
        if (A_ext.cols() > 0) llt.matrixL().solveInPlace(Aw.middleRows(r0, m));
        llt.matrixL().solveInPlace(bw.segment(r0, m));
        ok = Aw.middleRows(r0, m).allFinite() && bw.segment(r0, m).allFinite();
      }
    }
    if (!ok) {  // the sample carries no evidence for this state
      Aw.middleRows(r0, m).setZero();
      bw.segment(r0, m).setZero();
    }
    usable[i] = ok;
    usable_rows[i + 1] = usable_rows[i] + (ok ? m : 0);
  }

  const bool diagnostics = settings.window_diagnostics;
  const std::vector<window::RowsFit> fits = scoring::fit_windows(
      {Aw, bw, rows.offset, prior}, fitted, W, diagnostics, settings.incremental_windows);
  std::vector<double> per_dof(starts.size(), std::numeric_limits<double>::infinity());
  std::vector<double> inflation(starts.size(), 1.0);
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const std::size_t j = starts[k];
    const double used = static_cast<double>(usable_rows[j + W] - usable_rows[j] + np);
    const double dof = used - static_cast<double>(fits[k].rank);
    if (dof > 0.0) {
      per_dof[k] = fits[k].chi2 / dof;
      inflation[k] = used / dof;
    }
  }

  // R^2 of each fitted window that some sample reads, of the unweighted
  // rows at the window's estimate.
  std::vector<Eigen::VectorXd> r2_at(starts.size());
  for (std::size_t i = 0; i < n && diagnostics; ++i) {
    const std::size_t a = fitted_window_of(i, settings.alignment);
    if (std::isfinite(per_dof[a]) && r2_at[a].size() == 0) r2_at[a] = fits[a].x;
  }
  // Without diagnostics no window is read: sliding the factor over every row
  // only to evaluate nothing was 6-9% of a run (callgrind, 2026-12-25).
  const std::vector<double> r2 =
      diagnostics ? scoring::window_r2({A_ext, b, rows.offset, no_prior}, rows.row_kind, fitted, W,
                                       r2_at, settings.incremental_windows)
                  : std::vector<double>();
  r2_at.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = diagnostics ? fitted_window_of(i, settings.alignment) : 0;
    if (diagnostics && std::isfinite(per_dof[a])) {
      const double dof = fits[a].chi2 / per_dof[a];
      out.windows.residual_std[i] = std::sqrt(per_dof[a]);
      out.windows.condition[i] = fits[a].condition;
      out.windows.accepted[i] = fits[a].chi2 <= chi2_quantile(dof, kAcceptanceZ);
      out.windows.r2[i] = r2[a];
    }
    if (!usable[i]) {
      out.score[i] = worst_sample;
      continue;
    }
    // Among the fitted windows that contain sample i.
    const std::size_t none = starts.size();
    std::size_t best = none;
    const std::size_t lo = i + 1 >= W ? i + 1 - W : 0, hi = std::min(i, n - W);
    for (std::size_t k = starts.first_at_or_after(lo); k < starts.size() && starts[k] <= hi; ++k)
      if (std::isfinite(per_dof[k]) && (best == none || per_dof[k] < per_dof[best])) best = k;
    if (best == none) {
      out.score[i] = worst_sample;
      continue;
    }
    const Eigen::Index r0 = rows.offset[i], m = rows.rows_of(i);
    const Eigen::VectorXd e = bw.segment(r0, m) - Aw.middleRows(r0, m) * fits[best].x;
    double s = 0.0;
    for (Eigen::Index r = 0; r < m; ++r)
      s +=
          log_kappa - 0.5 * shrink * std::min(e(r) * e(r) * inflation[best], settings.residual_cap);
    out.score[i] = s;
  }
  return out;
}

StateScores paper_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                         const ScoreSettings& settings) {
  const std::size_t n = poses.size();
  StateScores out = empty_scores(n);
  if (n == 0) return out;
  const std::size_t W = std::min(settings.window, n);
  const double per_row = std::log(settings.outlier_scale);
  const double rows_per_sample = static_cast<double>(expected_rows(state));
  const StateRows rows = state_rows(state, poses);
  SolveOptions options;
  options.estimator = settings.estimator == FitMethod::tls ? Estimator::tls : Estimator::ls;
  options.max_std = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = aligned_window_start(i, n, W, settings.alignment);
    const Eigen::Index r0 = rows.offset[a], m = rows.offset[a + W] - r0;
    LinearSystem sys;
    sys.A = rows.A.middleRows(r0, m);
    sys.b = rows.b.segment(r0, m);
    sys.unknowns = rows.unknowns;
    sys.row_kind.assign(rows.row_kind.begin() + r0, rows.row_kind.begin() + r0 + m);
    for (std::size_t s = a; s < a + W; ++s)
      sys.row_sample.insert(sys.row_sample.end(), static_cast<std::size_t>(rows.rows_of(s)),
                            static_cast<int>(s));
    const Solution sol = solve_system(sys, options);
    const bool accepted =
        sol.r2 >= settings.r2_threshold && sol.condition_number <= settings.condition_limit;
    out.windows.r2[i] = sol.r2;
    out.windows.condition[i] = sol.condition_number;
    out.windows.residual_std[i] = sol.residual_std;
    out.windows.accepted[i] = accepted;
    out.score[i] = (accepted ? per_row : -per_row) * rows_per_sample;
  }
  return out;
}

}  // namespace contactid
