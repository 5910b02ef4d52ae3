#include "contactid/stream/certified_fit.hpp"

#include <Eigen/QR>
#include <array>
#include <cmath>
#include <limits>

namespace contactid::stream {
namespace {

// As window_fit.cpp: bounded sizes, no allocation.
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, window::kMaxUnknowns,
                                  window::kMaxUnknowns>;

// Far larger than the rounding of the bound and of the SVD's condition
// (both ~k eps times the condition, relative), so a decision taken with it
// is the one the SVD would take.
constexpr double kMargin = 10.0;

// ||S^-1||_F of an upper-triangular S, by back substitution of the unit
// vectors: column c of S^-1 is zero below row c, so this is k^3 / 6
// multiply-adds in plain loops. Eigen's triangular solve against the
// identity did the same arithmetic through its blocked matrix kernel, whose
// set-up cost more than the solve at these sizes (half of certified_fit's
// time in the stream). A zero on the diagonal gives a non-finite norm, as
// the solve did, and the caller then asks fit_window.
double inverse_frobenius_norm(const SmallMatrix& S) {
  const Eigen::Index k = S.rows();
  std::array<double, window::kMaxUnknowns> y{};
  double sum = 0.0;
  for (Eigen::Index c = 0; c < k; ++c) {
    y[static_cast<std::size_t>(c)] = 1.0 / S(c, c);
    for (Eigen::Index i = c - 1; i >= 0; --i) {
      double dot = 0.0;
      for (Eigen::Index l = i + 1; l <= c; ++l) dot += S(i, l) * y[static_cast<std::size_t>(l)];
      y[static_cast<std::size_t>(i)] = -dot / S(i, i);
    }
    for (Eigen::Index i = 0; i <= c; ++i)
      sum += y[static_cast<std::size_t>(i)] * y[static_cast<std::size_t>(i)];
  }
  return std::sqrt(sum);
}

}  // namespace

window::WindowFit certified_fit(const window::RowFactor& factor, double rank_threshold) {
  const Eigen::Index k = factor.unknowns();
  if (k == 0 || factor.rows() < static_cast<std::size_t>(k))
    return window::fit_window(factor, rank_threshold);
  const window::FactorMatrix& T = factor.triangle();
  // The scaling, S and rhs exactly as fit_window makes them.
  window::UnknownVector scale(k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const double norm = T.col(j).head(j + 1).norm();
    scale(j) = norm > 0.0 ? norm : 1.0;
  }
  const SmallMatrix S = T.topLeftCorner(k, k) * scale.cwiseInverse().asDiagonal();
  const window::UnknownVector rhs = T.col(k).head(k);
  const double f = inverse_frobenius_norm(S);
  const double root_k = std::sqrt(static_cast<double>(k));
  window::WindowFit fit;
  fit.condition = std::numeric_limits<double>::quiet_NaN();
  if (std::isfinite(f) && root_k * f * rank_threshold * kMargin < 1.0) {
    // fit_window's fast path: full rank, back substitution.
    fit.rank = k;
    fit.x = S.triangularView<Eigen::Upper>().solve(rhs).cwiseQuotient(scale);
    fit.chi2 = window::residual_sum_of_squares(factor, fit.x);
    return fit;
  }
  if (std::isfinite(f) && f / root_k * rank_threshold > kMargin) {
    // fit_window's pivoted QR, as it runs it.
    Eigen::ColPivHouseholderQR<SmallMatrix> qr(k, k);
    qr.setThreshold(rank_threshold);
    qr.compute(S);
    fit.rank = qr.rank();
    fit.x = qr.solve(rhs).cwiseQuotient(scale);
    fit.chi2 = window::residual_sum_of_squares(factor, fit.x);
    return fit;
  }
  return window::fit_window(factor, rank_threshold);
}

}  // namespace contactid::stream
