// Least-squares fits from a RowFactor, with the same definitions as the
// segmentation's per-window fits (core/src/segment/state_scores.cpp):
//   * the columns of A are scaled to unit norm and the fit is a
//     column-pivoted QR with relative pivot threshold rank_threshold: a
//     direction below it is not fitted (it keeps its residual and takes no
//     degree of freedom), and the estimate is Eigen's basic solution;
//   * chi2 = |b - A x|^2 (the residual sum of squares of the rows given:
//     chi^2 when they are whitened);
//   * condition = s_max / s_min of the column-scaled A, infinite when the
//     window has fewer rows than unknowns;
//   * R^2 = 1 - SSR / SST with SST about the mean of each row kind, NaN when
//     SST is 0.
// A factor holds the window's [A b] only through its triangle T, and every
// one of these is a function of T: A D^-1 = Q (T_A D^-1) with the same column
// norms D, so the pivoted QR of the small T_A D^-1 makes the same pivot
// choices, rank and solution as that of the window's rows, and
// |b - A x|^2 = |T [-x; 1]|^2 for any x.
//
// moving_window_fits / moving_window_r2 run a SlidingWindowQR over a whole
// run of rows (StateRows layout: sample i's rows are [offset[i], offset[i+1]))
// and give every window of `window` samples, start 0 .. samples - window.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "contactid/window/row_factor.hpp"

namespace contactid::window {

/// The segmentation's relative pivot threshold.
inline constexpr double kRankThreshold = 1e-9;

using UnknownVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxUnknowns, 1>;

struct WindowFit {
  UnknownVector x;
  double chi2 = 0.0;
  Eigen::Index rank = 0;
  double condition = 0.0;
};

/// \param with_condition false: `condition` is left 0 and the fit always
/// takes the pivoted QR (cheaper than the condition number's SVD when only
/// the estimate is wanted).
WindowFit fit_window(const RowFactor& factor, double rank_threshold = kRankThreshold,
                     bool with_condition = true);

/// The same fit from the rows themselves (the from-scratch path: a
/// column-scaled pivoted QR of the window's own rows). Unlike a factor's fit
/// it also takes a window without rows (x = 0, nothing determined, condition
/// infinite).
struct RowsFit {
  Eigen::VectorXd x;
  double chi2 = std::numeric_limits<double>::quiet_NaN();
  Eigen::Index rank = 0;
  /// NaN when not asked for.
  double condition = std::numeric_limits<double>::quiet_NaN();
};
RowsFit fit_rows(const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b, bool with_condition = true,
                 double rank_threshold = kRankThreshold);

/// fit_rows' estimate for each column of B at once: column c of the result
/// is fit_rows(A, B.col(c)).x up to rounding (the same scaling, pivots and
/// rank, which depend on A alone). A basic solution is linear in the right
/// side, so the fit for B c is the result times c: the segmentation fits
/// b - A_f g for many values g of the columns held fixed from one
/// factorisation. Zero rows or columns of A give zeros.
/// \throw std::invalid_argument when A and B have different row counts.
Eigen::MatrixXd basic_solutions(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                const Eigen::Ref<const Eigen::MatrixXd>& B,
                                double rank_threshold = kRankThreshold);

/// |b - A x|^2 over the factor's rows.
double residual_sum_of_squares(const RowFactor& factor, const Eigen::Ref<const Eigen::VectorXd>& x);

/// R^2 of x over the factor's rows, centred per row kind (NaN when SST is 0).
double centred_r2(const RowFactor& factor, const Eigen::Ref<const Eigen::VectorXd>& x);

/// Runs a SlidingWindowQR of `window` samples over a run of rows (sample i's
/// are [offset[i], offset[i+1]) of A and b; row_kind, if not empty, one per
/// row) and calls visit(start, factor) for every full window, or, when
/// `starts` is given (ascending), for those only, stopping after the last.
/// Throws std::invalid_argument when the layout does not match.
void slide_windows(const Eigen::Ref<const Eigen::MatrixXd>& A,
                   const Eigen::Ref<const Eigen::VectorXd>& b, std::span<const int> row_kind,
                   std::span<const Eigen::Index> offset, std::size_t window,
                   std::optional<std::span<const std::size_t>> starts,
                   const std::function<void(std::size_t start, const RowFactor&)>& visit);

/// Fits of every window of `window` samples (window <= samples). `prior` rows
/// [A_p b_p], if given (columns as A's, one more for b_p), belong to every
/// window, as likelihood_scores' prior rows for values held fixed.
std::vector<WindowFit> moving_window_fits(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                          std::span<const Eigen::Index> offset, std::size_t window,
                                          const Eigen::MatrixXd* prior = nullptr);

/// R^2 of window j at x[j], for every window j of `window` samples.
std::vector<double> moving_window_r2(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                     std::span<const int> row_kind,
                                     std::span<const Eigen::Index> offset, std::size_t window,
                                     std::span<const Eigen::VectorXd> x);

}  // namespace contactid::window
