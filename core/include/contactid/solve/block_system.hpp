// A LinearSystem stored by row blocks: consecutive rows and, for each block,
// the values of the few columns its rows touch. A state's system over S
// segments has k = g + S l columns (globals plus each segment's window
// constants), of which every row touches g + l; stored densely it takes rows
// x k doubles for A and again for Z, which grows as the square of the log
// length (a 10-minute 1 kHz log: gigabytes per state). By blocks it takes
// about rows x (g + l), and the solvers work on the blocks directly.
//
// Which columns a row touches: those where A or, with instruments, Z is not
// exactly zero (NaN counts as touched, so the finiteness check sees it).
// Blocks are formed by one rule wherever they are made (from a dense system,
// from a state's rows, from a column subset), so the same system always has
// the same blocks and the solvers give the same bits whichever way it was
// built.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "contactid/solve/linear_system.hpp"

namespace contactid {

struct SystemBlock {
  Eigen::Index first = 0;             ///< the block's first row
  std::vector<Eigen::Index> columns;  ///< the columns its rows touch, ascending
  Eigen::MatrixXd A;                  ///< rows x columns.size(): A(first + i, columns[q])
  Eigen::MatrixXd Z;                  ///< the same for the instruments (empty without them)
  Eigen::Index count() const { return A.rows(); }
};

struct BlockSystem {
  Eigen::Index cols = 0;
  std::vector<SystemBlock> blocks;  ///< cover rows 0..rows()-1 in order
  Eigen::VectorXd b;
  std::vector<int> row_kind;
  std::vector<int> row_sample;
  std::vector<std::string> unknowns;
  bool instruments = false;  ///< whether the blocks carry Z

  Eigen::Index rows() const { return b.size(); }
};

/// The blocks of a dense system's zero pattern (A and, when it has the
/// shape of A, Z).
BlockSystem block_system(const LinearSystem& dense);

/// The dense system (tests, and the few users that need whole columns).
LinearSystem dense_system(const BlockSystem& system);

/// The system of the columns `keep` (ascending), re-blocked: b, kinds and
/// samples unchanged. With everything kept, the same system.
BlockSystem with_columns(const BlockSystem& system, std::span<const Eigen::Index> keep);

/// The dense rows x cols.size() matrix of A's columns `cols` (few columns,
/// e.g. the globals moved to the right-hand side).
Eigen::MatrixXd dense_columns(const BlockSystem& system, std::span<const Eigen::Index> cols);

/// A x.
Eigen::VectorXd times(const BlockSystem& system, const Eigen::VectorXd& x);

/// One row's entries: columns (distinct, any order) and the values of A and
/// Z there (z unused without instruments).
struct RowEntries {
  std::vector<Eigen::Index> columns;
  std::vector<double> a, z;
};

/// Fills a system's blocks from its rows' entries: `entries(i, out)` is
/// called twice per row (the blocks first, then their values); entries that
/// are zero in A and Z touch nothing. `system` has cols, b, the bookkeeping
/// and `instruments` set; its blocks are replaced.
void assemble_blocks(BlockSystem& system,
                     const std::function<void(Eigen::Index, RowEntries&)>& entries);

}  // namespace contactid
