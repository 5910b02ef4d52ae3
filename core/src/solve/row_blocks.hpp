// Products and triangular factors of tall systems stored by row blocks
// (contactid/solve/block_system.hpp). Dense products and QR cost rows x k^2,
// which grows as the square of the log length (k grows with the number of
// segments); over the row blocks they cost rows x (g + l)^2, linear in the
// log.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "contactid/solve/block_system.hpp"

namespace contactid::solve_detail {

/// Consecutive rows and the columns any of them touches (ascending).
struct RowBlock {
  Eigen::Index first = 0, count = 0;
  std::vector<Eigen::Index> columns;
};

/// The blocking rule: rows 0..m-1 in order, `row_columns(i, out)` giving the
/// columns row i touches (any order, k columns in all); a block grows while
/// its columns stay within twice those of its first row and its rows within
/// a bound.
std::vector<RowBlock> row_blocks(
    Eigen::Index m, Eigen::Index k,
    const std::function<void(Eigen::Index, std::vector<Eigen::Index>&)>& row_columns);

using BlockPart = Eigen::MatrixXd SystemBlock::*;  ///< &SystemBlock::A or &SystemBlock::Z

/// X^T Y for two parts of the system's blocks (k x k).
Eigen::MatrixXd block_cross(const BlockSystem& system, BlockPart X, BlockPart Y);

/// (A - Z)^T (A - Z), without forming A - Z.
Eigen::MatrixXd block_gram_of_difference(const BlockSystem& system);

/// X^T Y for a part of the blocks and any dense Y of the system's rows (k x Y.cols()).
Eigen::MatrixXd block_cross_dense(const BlockSystem& system, BlockPart X, const Eigen::MatrixXd& Y);

/// The triangular factor of [A Y] (Y any columns of the system's rows, e.g.
/// the right-hand side): a (k + c) x (k + c) matrix T with [A Y] = Q T for
/// some Q with orthonormal columns, so T^T T = [A Y]^T [A Y] and T has the
/// singular values and right singular vectors of [A Y]. Y's columns are
/// ordered last: T.topLeftCorner(k, k) is the factor of A and
/// T.topRightCorner(k, c) is Q_A^T Y. Blockwise Householder QR with the
/// columns ordered by the last row that touches them, so that a block's rows
/// only meet the factor rows of its own columns.
Eigen::MatrixXd triangular_factor(const BlockSystem& system, const Eigen::MatrixXd& Y);

}  // namespace contactid::solve_detail
