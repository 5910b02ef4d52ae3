// The RowFactor of the last `window` samples of a stream, kept up to date
// with O(1) work per sample in the worst case, not only on average (issue 5,
// items 1 and 3: a live estimator beside a control loop is judged by its
// slowest sample).
//
// Why not windowed normal equations or QR downdating: both remove the
// leaving sample by subtraction. Normal equations square the condition
// number (the c1 model's column-scaled windows reach ~1e5, so A^T A ~1e10
// and the estimate keeps ~6 digits) and downdating is forward-unstable in
// the same directions; both also accumulate rounding over a long stream and
// need re-anchoring. Instead the window is aggregated from factors of
// exactly its own rows (sliding-window aggregation, Tangwongsan, Hirzel &
// Schneider 2017), in blocks of b = max(1, window / 2) consecutive samples:
//   * the current block c is kept as its prefix factor (its samples so far),
//     and as `ext`, the previous block's whole factor merged with that
//     prefix, both updated as each sample arrives (its rows reflected in,
//     row_factor.hpp);
//   * the block before it, c - 1, has its rows stored, and at each push one
//     of its suffix factors (samples i .. end of the block) is built from
//     them, newest first, so that all b are ready when block c ends;
//   * with b <= window / 2 the window's oldest sample is then always in block
//     c - 2, whose suffixes are complete, or is the first of block c - 1: the
//     window's factor is a suffix of block c - 2 merged with `ext` (one merge
//     of two (k+1)-square triangles, O(k^3)), or `ext` itself.
// A push thus rotates its rows into two factors and one sample's rows into a
// suffix: about one row update per row more than the amortised two-stack
// queue (which rebuilt `window` suffix factors at once every `window`
// samples, so that one sample in `window` cost several times the others),
// and none ever more. Nothing is removed by subtraction, so every window's
// factor is an orthogonal reduction of exactly that window's rows: as
// accurate as a from-scratch Householder QR at any position in any stream,
// re-anchored with every block.
#pragma once

#include <array>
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
  std::size_t samples() const { return pushed_ < window_ ? pushed_ : window_; }
  std::size_t window() const { return window_; }
  bool full() const { return samples() == window_; }

  /// The factor of the samples held. Valid until the next push.
  const RowFactor& current();

  /// Rows the last push rotated into a factor: bounded by three times the
  /// largest sample's rows, whatever the window (the worst case above).
  std::size_t rows_rotated_by_last_push() const { return rows_rotated_; }

 private:
  // The stored rows of one block: [A b] row-major, unknowns + 1 per row,
  // their kinds, and where each sample's rows begin.
  struct BlockRows {
    std::vector<double> values;
    std::vector<int> kinds;
    std::vector<std::size_t> sample_begin;
    void clear();
  };

  void start_block(std::size_t block);
  // Builds suffix factor `sample` of block `block` from the one after it.
  void build_suffix(std::size_t block, std::size_t sample);

  Eigen::Index unknowns_;
  std::size_t window_;
  bool track_kinds_;
  std::size_t block_size_;
  std::size_t pushed_ = 0;
  // Indexed by block parity: the current block's rows and the previous
  // one's; the suffixes being built (previous block) and those in use (the
  // block before it).
  std::array<BlockRows, 2> rows_;
  std::array<std::vector<RowFactor>, 2> suffixes_;
  RowFactor prefix_;  // the current block's samples so far
  RowFactor ext_;     // the previous block's whole factor merged with prefix_
  RowFactor merged_;
  std::size_t rows_rotated_ = 0;
};

}  // namespace contactid::window
