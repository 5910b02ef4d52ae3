// A sample's whitened residual, L^-1 (b - A y) with L L^T the residual's
// covariance under the pose noise at this y, written once for doubles and
// for Ceres' Jets (the covariance moves with y: orientation noise enters A).
#pragma once

#include <cmath>

#include "refine_problem.hpp"

namespace contactid::refinement {

/// Relative floor on the covariance's diagonal: keeps the Cholesky factor
/// defined where a row happens to be insensitive to the pose.
inline constexpr double kCovarianceFloor = 1e-12;

/// Where the Huber loss on a sample's whitened residual norm turns linear:
/// `huber_scale` noise stds per row, scaled by the root of the sample's rows
/// (the Ceres loss and the instrumented solve's weights agree on it).
inline double huber_threshold(double huber_scale, Eigen::Index rows) {
  return huber_scale * std::sqrt(static_cast<double>(rows));
}

/// `y` has one entry per column of s.A; `tilt` one per s.tilts (the angles'
/// values; may be null when s.tilts is empty); `out` one per row. The noise
/// directions d_k are held at the rows' own tilt (a degree moves them by
/// ~2%, and refine() relinearises there).
template <typename T>
void whitened_residual(const SampleRows& s, const T* y, const T* tilt, T* out) {
  using std::sqrt;
  const Eigen::Index m = s.A.rows(), n = s.A.cols();
  T e[kMaxSampleRows], d[6][kMaxSampleRows], L[kMaxSampleRows][kMaxSampleRows];
  for (Eigen::Index i = 0; i < m; ++i) {
    e[i] = T(s.b(i));
    for (Eigen::Index j = 0; j < n; ++j) e[i] -= s.A(i, j) * y[j];
    for (std::size_t k = 0; k < s.tilts.size(); ++k) {
      const TiltColumn& c = s.tilts[k];
      T moved = T(c.db(i));
      for (Eigen::Index j = 0; j < n; ++j) moved -= c.dA(i, j) * y[j];
      e[i] += (tilt[k] - T(c.at)) * moved;
    }
    for (std::size_t k = 0; k < 6; ++k) {
      d[k][i] = T(s.db[k](i));
      for (Eigen::Index j = 0; j < n; ++j) d[k][i] -= s.dA[k](i, j) * y[j];
    }
  }
  // Cholesky of C = sum_k d_k d_k^T + the curvature's part, row by row.
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) {
      T c = T(0.0);
      for (std::size_t k = 0; k < 6; ++k) c += d[k][i] * d[k][j];
      if (s.curvature.size() != 0) c += T(s.curvature(i, j));
      if (i == j) c *= T(1.0 + kCovarianceFloor);
      for (Eigen::Index q = 0; q < j; ++q) c -= L[i][q] * L[j][q];
      L[i][j] = i == j ? sqrt(c) : c / L[j][j];
    }
  for (Eigen::Index i = 0; i < m; ++i) {
    T v = e[i];
    for (Eigen::Index q = 0; q < i; ++q) v -= L[i][q] * out[q];
    out[i] = v / L[i][i];
  }
}

/// The Cholesky factor L of the residual covariance at y (doubles), for the
/// Cramér-Rao bound, whose whitening is held at the estimate.
Eigen::MatrixXd residual_factor(const SampleRows& s, const Eigen::VectorXd& y);

}  // namespace contactid::refinement
