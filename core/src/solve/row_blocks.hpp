// Products and triangular factors of tall systems whose columns are mostly
// zero. A state's system over S segments has its global parameters in every
// row but each segment's window constants only in that segment's rows: k =
// g + S l columns, of which each row touches g + l. Dense products and QR
// cost rows x k^2, which grows as the square of the log length (k grows with
// the number of segments); over the row blocks below they cost rows x (g +
// l)^2, linear in the log. The results are the dense ones up to the order of
// rounding (sums of the same nonzero terms in another order).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace contactid::solve_detail {

/// Consecutive rows and the columns any of them touches (sorted).
struct RowBlock {
  Eigen::Index first = 0, count = 0;
  std::vector<Eigen::Index> columns;
};

/// Row blocks of the union zero pattern of the matrices (all with the same
/// number of rows and columns): consecutive rows, each block touching few
/// columns where the pattern allows it.
std::vector<RowBlock> row_blocks(const std::vector<const Eigen::MatrixXd*>& matrices);

/// X^T Y for X and Y zero outside the blocks' columns (k x k).
Eigen::MatrixXd block_cross(const std::vector<RowBlock>& blocks, const Eigen::MatrixXd& X,
                            const Eigen::MatrixXd& Y);

/// (X - Y)^T (X - Y) for X and Y zero outside the blocks' columns, without
/// forming X - Y.
Eigen::MatrixXd block_gram_of_difference(const std::vector<RowBlock>& blocks,
                                         const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y);

/// X^T Y for X zero outside the blocks' columns and any Y (k x Y.cols()).
Eigen::MatrixXd block_cross_dense(const std::vector<RowBlock>& blocks, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& Y);

/// The triangular factor of [X Y] (X zero outside the blocks' columns, Y any
/// columns, e.g. the right-hand side): a (k + c) x (k + c) matrix T with
/// [X Y] = Q T for some Q with orthonormal columns, so T^T T = [X Y]^T [X Y]
/// and T has the singular values and right singular vectors of [X Y]. Y's
/// columns are ordered last: T's first k rows are zero in the columns of Y
/// only through Q^T Y, i.e. T.topLeftCorner(k, k) is the factor of X and
/// T.topRightCorner(k, c) is Q_X^T Y. Blockwise Householder QR with the
/// columns ordered by the last row that touches them, so that a block's rows
/// only meet the factor rows of its own columns.
Eigen::MatrixXd triangular_factor(const std::vector<RowBlock>& blocks, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& Y);

}  // namespace contactid::solve_detail
