// The RowFactor of the last `window` samples of a stream, kept up to date
// with O(1) amortised work per sample (issue 5, item 1).
//
// Why not windowed normal equations or QR downdating: both remove the
// leaving sample by subtraction. Normal equations square the condition
// number (the c1 model's column-scaled windows reach ~1e5, so A^T A ~1e10
// and the estimate keeps ~6 digits) and downdating is forward-unstable in
// the same directions; both also accumulate rounding over a long stream and
// need re-anchoring. Instead the window is a queue made of two stacks
// (sliding-window aggregation, e.g. Tangwongsan, Hirzel & Schneider 2017):
//   * the back holds the samples pushed since the last flip, and one factor
//     of all of them, updated by Givens rotations as each sample arrives;
//   * the front holds older samples as suffix factors: front[i] stands for
//     samples i .. end of the front; the oldest sample leaves by moving the
//     front's start one place;
//   * when the front runs empty, the back's samples are flipped into it,
//     their suffix factors rebuilt from the stored rows (about one extra row
//     update per sample, amortised);
//   * the window's factor is front[start] merged with the back factor: one
//     merge of two (k+1)-square triangles, O(k^3), independent of the window.
// Nothing is ever removed by subtraction, so every window's factor is an
// orthogonal reduction of exactly that window's rows: as accurate as a
// from-scratch Householder QR at any position in any stream, and the flip is
// a full re-anchoring every `window` samples for free. The cost per sample
// is amortised: a flip rebuilds up to `window` suffix factors at once.
#pragma once

#include <cstddef>
#include <vector>

#include "contactid/window/row_factor.hpp"

namespace contactid::window {

class SlidingWindowQR {
 public:
  /// \param track_kinds whether rows carry kinds (for R^2), see RowFactor.
  /// \throw std::invalid_argument when window is 0 or unknowns is too large.
  SlidingWindowQR(Eigen::Index unknowns, std::size_t window, bool track_kinds = true);

  /// Appends one sample's rows (possibly none) and, once `window` samples are
  /// held, drops the oldest. kinds as in RowFactor::add_rows.
  void push(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
            std::span<const int> kinds);

  /// Samples currently held (at most window()).
  std::size_t samples() const { return front_size() + back_samples(); }
  std::size_t window() const { return window_; }
  bool full() const { return samples() == window_; }

  /// The factor of the samples held. Valid until the next push.
  const RowFactor& current();

 private:
  std::size_t front_size() const { return front_end_ - front_begin_; }
  std::size_t back_samples() const { return back_row_begin_.size(); }
  void drop_oldest();
  void flip();

  Eigen::Index unknowns_;
  std::size_t window_;
  bool track_kinds_;
  // Front: suffix factors of [front_begin_, front_end_).
  std::vector<RowFactor> front_;
  std::size_t front_begin_ = 0, front_end_ = 0;
  // Back: the samples' rows ([A b] row-major, unknowns + 1 per row), kinds,
  // where each sample's rows begin, and the factor of all of them.
  std::vector<double> back_rows_;
  std::vector<int> back_kinds_;
  std::vector<std::size_t> back_row_begin_;
  RowFactor back_;
  RowFactor merged_;
};

}  // namespace contactid::window
