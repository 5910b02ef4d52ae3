// The from-scratch reference of one moving window, for the incremental
// window's test and benchmark: the same fit as the segmentation's per-window
// reference path, window::fit_rows (core/src/window/window_fit.cpp) and
// centred_r2_of (core/src/segment/window_fits.cpp), written out again on the
// window's own rows, with Eigen's SVD for the condition number: an oracle
// kept apart from the code it checks, not a copy to fold. The benchmarks'
// from-scratch baseline times window::fit_rows, not this.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace contactid::test {

struct ScratchFit {
  Eigen::VectorXd x;
  double chi2 = std::numeric_limits<double>::quiet_NaN();
  Eigen::Index rank = 0;
  double condition = std::numeric_limits<double>::quiet_NaN();
};

// Least squares of b ~ A x on column-scaled A with rank detection.
inline ScratchFit scratch_fit(const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::VectorXd>& b,
                              double rank_threshold = 1e-9) {
  ScratchFit fit;
  const Eigen::Index k = A.cols();
  if (k == 0) {
    fit.chi2 = b.squaredNorm();
    fit.condition = 1.0;
    return fit;
  }
  Eigen::VectorXd scale = A.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < k; ++j)
    if (!(scale(j) > 0.0)) scale(j) = 1.0;
  const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As.rows(), k);
  qr.setThreshold(rank_threshold);
  qr.compute(As);
  fit.rank = qr.rank();
  fit.x = qr.solve(b).cwiseQuotient(scale);
  fit.chi2 = (b - A * fit.x).squaredNorm();
  const Eigen::Index r = std::min<Eigen::Index>(k, As.rows());
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(r, k).triangularView<Eigen::Upper>();
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(R).singularValues();
  fit.condition = s(s.size() - 1) > 0.0 && r == k ? s(0) / s(s.size() - 1)
                                                  : std::numeric_limits<double>::infinity();
  return fit;
}

// R^2 = 1 - SSR / SST with SST about the mean of each row kind; NaN when SST is 0
// (kinds are small non-negative integers, so per-kind sums live in a vector).
inline double scratch_centred_r2(const Eigen::Ref<const Eigen::VectorXd>& b,
                                 const Eigen::Ref<const Eigen::VectorXd>& e,
                                 std::span<const int> kinds) {
  std::vector<std::pair<double, int>> sums;
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    const auto kind = static_cast<std::size_t>(kinds[static_cast<std::size_t>(i)]);
    if (kind >= sums.size()) sums.resize(kind + 1, {0.0, 0});
    sums[kind].first += b(i);
    sums[kind].second += 1;
  }
  double sst = 0.0;
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    const auto& s = sums[static_cast<std::size_t>(kinds[static_cast<std::size_t>(i)])];
    const double d = b(i) - s.first / s.second;
    sst += d * d;
  }
  return sst > 0.0 ? 1.0 - e.squaredNorm() / sst : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace contactid::test
