// Everything a least-squares fit of b ~ A x needs from a block of rows, in
// O(k^2) memory however many rows: the upper-triangular factor T of [A b]
// ([A b] = Q T, Q with orthonormal columns), the number of rows, and per row
// kind the count, mean and centred sum of squares of b (for R^2 centred per
// kind, DESIGN.md section 4).
//
// Rows are added by Householder reflections, one per column for a whole
// block of rows (a sample's rows, or another factor's triangle when two are
// merged): the same arithmetic as a Givens rotation per row and column, but
// one square root and division per column and block instead of per row, which
// is what bounded its speed (each waits for the one before). A factor is
// always the result of an orthogonal (backward-stable) reduction of exactly
// its own rows: nothing is ever subtracted out, which is
// what keeps the moving window (sliding_window.hpp) exact over any stream
// length. The per-kind moments use Welford's update and Chan's merge, which
// do not cancel the way sum(b^2) - n mean^2 does.
//
// Sizes are bounded at compile time (kMaxUnknowns, kMaxRowKinds) so that no
// operation allocates: the moving window does a few of them per sample.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>

namespace contactid::window {

/// Most unknowns a factor can hold (the largest contact state of the
/// peg-in-hole network has 8 with its window constants).
inline constexpr Eigen::Index kMaxUnknowns = 15;
/// Row kinds are 0 .. kMaxRowKinds - 1 (build_state_system: contact * 3 + row).
inline constexpr int kMaxRowKinds = 24;

using FactorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor,
                                   kMaxUnknowns + 1, kMaxUnknowns + 1>;

/// Count, mean and centred sum of squares of the b of one row kind.
struct KindMoments {
  double count = 0.0;
  double mean = 0.0;
  double m2 = 0.0;

  void add(double value);
  void merge(const KindMoments& other);
};

class RowFactor {
 public:
  RowFactor() = default;
  /// An empty factor for `unknowns` columns of A.
  /// \throw std::invalid_argument when unknowns exceeds kMaxUnknowns.
  explicit RowFactor(Eigen::Index unknowns);
  // Copies only what is in use (the triangle's n x n values, the kinds
  // seen): the moving windows copy factors several times per sample, and
  // most kinds are empty.
  RowFactor(const RowFactor& other);
  RowFactor& operator=(const RowFactor& other);

  /// Adds rows [A b]; kinds[i] is row i's kind, or `kinds` is empty for rows
  /// that take no part in R^2 (prior rows, whitened rows).
  /// \throw std::invalid_argument on a size mismatch or a kind out of range.
  void add_rows(const Eigen::Ref<const Eigen::MatrixXd>& A,
                const Eigen::Ref<const Eigen::VectorXd>& b, std::span<const int> kinds);
  /// Adds one row [a^T beta] (unknowns + 1 values) of kind `kind`, or of no
  /// kind when kind < 0. \throw std::invalid_argument as add_rows.
  void add_row(std::span<const double> row_with_b, int kind);
  /// Adds kinds.size() rows stored one after the other, unknowns + 1 values
  /// each, row i of kind kinds[i] (< 0: none), as one block.
  /// \throw std::invalid_argument as add_rows.
  void add_row_block(std::span<const double> rows_with_b, std::span<const int> kinds);
  /// Adds the rows that `other` stands for (its triangular factor and moments).
  void merge(const RowFactor& other);
  /// Back to no rows, keeping the number of unknowns.
  void clear();

  Eigen::Index unknowns() const { return unknowns_; }
  /// Rows added so far (merged factors included).
  std::size_t rows() const { return rows_; }
  /// (unknowns + 1) square, upper triangular: T^T T = [A b]^T [A b].
  const FactorMatrix& triangle() const { return triangle_; }
  /// Sum over the kinds of the squared deviations of b from its kind's mean.
  double centred_total_sum_of_squares() const;
  const KindMoments& kind(int k) const { return kinds_[static_cast<std::size_t>(k)]; }

 private:
  // Rows reduced by one reflection per column (a sample has a few).
  static constexpr std::size_t kBlockRows = 8;
  // Reduces [triangle; block] to the triangle, m rows of unknowns + 1 values;
  // first >= 0: row i of the block is zero before column first + i (a
  // triangle's rows from row `first`); first < 0: a dense block. The block
  // is overwritten.
  void reflect_in(double* block, Eigen::Index m, Eigen::Index first);

  Eigen::Index unknowns_ = 0;
  std::size_t rows_ = 0;
  FactorMatrix triangle_;
  std::array<KindMoments, kMaxRowKinds> kinds_{};
  int kinds_used_ = 0;  // one past the highest kind seen
};

}  // namespace contactid::window
