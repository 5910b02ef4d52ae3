#include "contactid/window/window_fit.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "contactid/window/sliding_window.hpp"
#include "contactid/window/small_svd.hpp"

namespace contactid::window {
namespace {

// Bounded sizes: the fits allocate nothing.
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxUnknowns, kMaxUnknowns>;

}  // namespace

void slide_windows(const Eigen::Ref<const Eigen::MatrixXd>& A,
                   const Eigen::Ref<const Eigen::VectorXd>& b, std::span<const int> row_kind,
                   std::span<const Eigen::Index> offset, std::size_t window,
                   std::optional<std::span<const std::size_t>> starts,
                   const std::function<void(std::size_t start, const RowFactor&)>& visit) {
  if (offset.empty() || A.rows() != b.size() || offset.back() != A.rows())
    throw std::invalid_argument("moving window: offsets do not match the rows");
  if (starts && starts->empty()) return;  // e.g. a run shorter than the window
  const std::size_t n = offset.size() - 1;
  if (window == 0 || window > n)
    throw std::invalid_argument("moving window: window must be in [1, samples]");
  const bool kinds = !row_kind.empty();
  if (kinds && row_kind.size() != static_cast<std::size_t>(A.rows()))
    throw std::invalid_argument("moving window: one row kind per row needed");
  if (starts &&
      (starts->back() > n - window ||
       std::adjacent_find(starts->begin(), starts->end(), std::greater_equal<>()) != starts->end()))
    throw std::invalid_argument(
        "moving window: starts must ascend strictly and end at the last full window or before");
  SlidingWindowQR queue(A.cols(), window, kinds);
  std::size_t next = 0;  // into *starts
  for (std::size_t i = 0; i < n; ++i) {
    if (starts && next == starts->size()) return;
    const Eigen::Index r0 = offset[i], m = offset[i + 1] - r0;
    queue.push(A.middleRows(r0, m), b.segment(r0, m),
               kinds ? row_kind.subspan(static_cast<std::size_t>(r0), static_cast<std::size_t>(m))
                     : std::span<const int>());
    if (i + 1 < window) continue;
    const std::size_t start = i + 1 - window;
    if (!starts) {
      visit(start, queue.current());
    } else if (start == (*starts)[next]) {
      visit(start, queue.current());
      ++next;
    }
  }
}

namespace {

// fit_rows' column scaling and pivoted QR of the scaled A (A has rows and
// columns).
struct ScaledQR {
  Eigen::VectorXd scale;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;

  ScaledQR(const Eigen::Ref<const Eigen::MatrixXd>& A, double rank_threshold)
      : scale(A.colwise().norm().transpose()), qr(A.rows(), A.cols()) {
    for (Eigen::Index j = 0; j < scale.size(); ++j)
      if (!(scale(j) > 0.0)) scale(j) = 1.0;
    qr.setThreshold(rank_threshold);
    qr.compute(A * scale.cwiseInverse().asDiagonal());
  }
};

}  // namespace

RowsFit fit_rows(const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& b, bool with_condition,
                 double rank_threshold) {
  RowsFit fit;
  const Eigen::Index k = A.cols();
  if (A.rows() == 0) {
    // A window of excluded samples only (outliers): nothing determined.
    fit.x = Eigen::VectorXd::Zero(k);
    fit.condition = std::numeric_limits<double>::infinity();
    return fit;
  }
  if (k == 0) {
    fit.chi2 = b.squaredNorm();
    fit.condition = 1.0;
    return fit;
  }
  const ScaledQR s(A, rank_threshold);
  fit.rank = s.qr.rank();
  fit.x = s.qr.solve(b).cwiseQuotient(s.scale);
  fit.chi2 = (b - A * fit.x).squaredNorm();
  if (!with_condition) return fit;
  // Fewer rows than unknowns: s_min is 0.
  if (A.rows() >= k) {
    const Eigen::MatrixXd R = s.qr.matrixR().topLeftCorner(k, k).triangularView<Eigen::Upper>();
    fit.condition = condition_number(R);
  } else {
    fit.condition = std::numeric_limits<double>::infinity();
  }
  return fit;
}

Eigen::MatrixXd basic_solutions(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                const Eigen::Ref<const Eigen::MatrixXd>& B, double rank_threshold) {
  if (A.rows() != B.rows())
    throw std::invalid_argument("basic_solutions: A and B have different numbers of rows");
  const Eigen::Index k = A.cols();
  if (A.rows() == 0 || k == 0) return Eigen::MatrixXd::Zero(k, B.cols());
  const ScaledQR s(A, rank_threshold);
  Eigen::MatrixXd X = s.qr.solve(B);
  X.array().colwise() /= s.scale.array();
  return X;
}

WindowFit fit_window(const RowFactor& factor, double rank_threshold, bool with_condition) {
  WindowFit fit;
  const Eigen::Index k = factor.unknowns();
  const FactorMatrix& T = factor.triangle();
  if (k == 0) {
    fit.chi2 = T(0, 0) * T(0, 0);
    fit.condition = 1.0;
    return fit;
  }
  UnknownVector scale(k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const double norm = T.col(j).head(j + 1).norm();
    scale(j) = norm > 0.0 ? norm : 1.0;
  }
  const SmallMatrix S = T.topLeftCorner(k, k) * scale.cwiseInverse().asDiagonal();
  const UnknownVector rhs = T.col(k).head(k);
  const double inf = std::numeric_limits<double>::infinity();
  if (with_condition && factor.rows() < static_cast<std::size_t>(k)) {
    fit.condition = inf;  // the scratch fit's R has fewer than k rows
  } else if (with_condition) {
    // Fast path: the scaled columns have unit norm, so s_max >= 1 and every
    // pivot of a pivoted QR is >= s_min >= 1 / condition relative to the
    // first (|R_11| = 1): below 1 / rank_threshold the rank is full, the
    // basic solution is the unique one and back substitution on the
    // triangle gives it without the pivoted QR.
    fit.condition = condition_number(S);
    if (fit.condition * rank_threshold < 1.0) {
      fit.rank = k;
      fit.x = S.triangularView<Eigen::Upper>().solve(rhs).cwiseQuotient(scale);
      fit.chi2 = residual_sum_of_squares(factor, fit.x);
      return fit;
    }
  }
  Eigen::ColPivHouseholderQR<SmallMatrix> qr(k, k);
  qr.setThreshold(rank_threshold);
  qr.compute(S);
  fit.rank = qr.rank();
  fit.x = qr.solve(rhs).cwiseQuotient(scale);
  fit.chi2 = residual_sum_of_squares(factor, fit.x);
  return fit;
}

double residual_sum_of_squares(const RowFactor& factor,
                               const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::Index k = factor.unknowns();
  if (x.size() != k)
    throw std::invalid_argument("residual_sum_of_squares: x has the wrong number of unknowns");
  const FactorMatrix& T = factor.triangle();
  // T [-x; 1]: rows 0..k-1 are T_b - T_A x, row k is the part of b no
  // column can reach.
  double ssr = T(k, k) * T(k, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    double e = T(i, k);
    for (Eigen::Index j = i; j < k; ++j) e -= T(i, j) * x(j);
    ssr += e * e;
  }
  return ssr;
}

double centred_r2(const RowFactor& factor, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const double sst = factor.centred_total_sum_of_squares();
  return sst > 0.0 ? 1.0 - residual_sum_of_squares(factor, x) / sst
                   : std::numeric_limits<double>::quiet_NaN();
}

std::vector<WindowFit> moving_window_fits(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                          std::span<const Eigen::Index> offset, std::size_t window,
                                          const Eigen::MatrixXd* prior) {
  RowFactor prior_rows(A.cols());
  if (prior) {
    if (prior->cols() != A.cols() + 1)
      throw std::invalid_argument("moving_window_fits: prior rows need A's columns and b");
    prior_rows.add_rows(prior->leftCols(A.cols()), prior->col(A.cols()), {});
  }
  std::vector<WindowFit> fits;
  fits.reserve(offset.size() > window ? offset.size() - window : 0);
  RowFactor with_prior(A.cols());
  slide_windows(A, b, {}, offset, window, std::nullopt, [&](std::size_t, const RowFactor& factor) {
    if (prior_rows.rows() == 0) {
      fits.push_back(fit_window(factor));
      return;
    }
    with_prior = factor;
    with_prior.merge(prior_rows);
    fits.push_back(fit_window(with_prior));
  });
  return fits;
}

std::vector<double> moving_window_r2(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                     std::span<const int> row_kind,
                                     std::span<const Eigen::Index> offset, std::size_t window,
                                     std::span<const Eigen::VectorXd> x) {
  if (row_kind.empty() && A.rows() > 0)
    throw std::invalid_argument("moving_window_r2: one row kind per row needed");
  std::vector<double> r2;
  r2.reserve(x.size());
  slide_windows(A, b, row_kind, offset, window, std::nullopt,
                [&](std::size_t start, const RowFactor& factor) {
                  if (start >= x.size())
                    throw std::invalid_argument("moving_window_r2: one estimate per window needed");
                  r2.push_back(centred_r2(factor, x[start]));
                });
  return r2;
}

}  // namespace contactid::window
