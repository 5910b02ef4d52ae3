#include "row_blocks.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <limits>
#include <numeric>

namespace contactid::solve_detail {
namespace {

// A block grows while its columns stay within twice those of its first row
// (c23's c2 and c3 rows alternate, each touching half of the segment's
// columns) and its rows within this many, which bounds the work of merging
// one block into the triangular factor.
constexpr Eigen::Index kMaxBlockRows = 256;

bool touches(const std::vector<const Eigen::MatrixXd*>& matrices, Eigen::Index i, Eigen::Index j) {
  for (const auto* M : matrices)
    if (!((*M)(i, j) == 0.0)) return true;  // NaN counts as touched
  return false;
}

// Columns ordered by the last row that touches them (then latest first row
// first): the factor row of a column then only ever meets the columns of the
// rows that touched it, a segment's window constants and the globals.
std::vector<Eigen::Index> column_order(const std::vector<RowBlock>& blocks, Eigen::Index k) {
  std::vector<Eigen::Index> first(static_cast<std::size_t>(k), -1), last(first);
  for (const auto& block : blocks)
    for (Eigen::Index j : block.columns) {
      auto& f = first[static_cast<std::size_t>(j)];
      if (f < 0) f = block.first;
      last[static_cast<std::size_t>(j)] = block.first + block.count - 1;
    }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (last[ua] != last[ub]) return last[ua] < last[ub];
    return first[ua] > first[ub];
  });
  return order;
}

}  // namespace

std::vector<RowBlock> row_blocks(const std::vector<const Eigen::MatrixXd*>& matrices) {
  std::vector<RowBlock> blocks;
  if (matrices.empty()) return blocks;
  const Eigen::Index m = matrices.front()->rows(), k = matrices.front()->cols();
  std::vector<unsigned char> in_block(static_cast<std::size_t>(k), 0);
  std::vector<Eigen::Index> row_columns;
  std::size_t limit = 0;
  auto close = [&]() {
    if (blocks.empty()) return;
    auto& cols = blocks.back().columns;
    std::sort(cols.begin(), cols.end());
    for (Eigen::Index j : cols) in_block[static_cast<std::size_t>(j)] = 0;
  };
  for (Eigen::Index i = 0; i < m; ++i) {
    row_columns.clear();
    for (Eigen::Index j = 0; j < k; ++j)
      if (touches(matrices, i, j)) row_columns.push_back(j);
    std::size_t added = 0;
    for (Eigen::Index j : row_columns) added += !in_block[static_cast<std::size_t>(j)];
    const bool fits = !blocks.empty() && blocks.back().count < kMaxBlockRows &&
                      blocks.back().columns.size() + added <= limit;
    if (!fits) {
      close();
      blocks.push_back(RowBlock{i, 0, {}});
      limit = std::max<std::size_t>(2 * row_columns.size(), 1);
    }
    RowBlock& block = blocks.back();
    ++block.count;
    for (Eigen::Index j : row_columns)
      if (!in_block[static_cast<std::size_t>(j)]) {
        in_block[static_cast<std::size_t>(j)] = 1;
        block.columns.push_back(j);
      }
  }
  close();
  return blocks;
}

Eigen::MatrixXd block_cross(const std::vector<RowBlock>& blocks, const Eigen::MatrixXd& X,
                            const Eigen::MatrixXd& Y) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(X.cols(), Y.cols());
  for (const auto& block : blocks) {
    const auto rows = Eigen::seqN(block.first, block.count);
    const Eigen::MatrixXd Xb = X(rows, block.columns), Yb = Y(rows, block.columns);
    out(block.columns, block.columns) += Xb.transpose() * Yb;
  }
  return out;
}

Eigen::MatrixXd block_gram_of_difference(const std::vector<RowBlock>& blocks,
                                         const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(X.cols(), X.cols());
  for (const auto& block : blocks) {
    const auto rows = Eigen::seqN(block.first, block.count);
    const Eigen::MatrixXd D = X(rows, block.columns) - Y(rows, block.columns);
    out(block.columns, block.columns) += D.transpose() * D;
  }
  return out;
}

Eigen::MatrixXd block_cross_dense(const std::vector<RowBlock>& blocks, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& Y) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(X.cols(), Y.cols());
  for (const auto& block : blocks) {
    const auto rows = Eigen::seqN(block.first, block.count);
    const Eigen::MatrixXd Xb = X(rows, block.columns);
    out(block.columns, Eigen::all) += Xb.transpose() * Y.middleRows(block.first, block.count);
  }
  return out;
}

Eigen::MatrixXd triangular_factor(const std::vector<RowBlock>& blocks, const Eigen::MatrixXd& X,
                                  const Eigen::MatrixXd& Y) {
  const Eigen::Index k = X.cols(), c = Y.cols(), total = k + c;
  // position[j]: where original column j (of [X Y]) stands in the factor's order.
  std::vector<Eigen::Index> order = column_order(blocks, k);
  for (Eigen::Index j = 0; j < c; ++j) order.push_back(k + j);
  std::vector<Eigen::Index> position(static_cast<std::size_t>(total));
  for (Eigen::Index p = 0; p < total; ++p) position[static_cast<std::size_t>(order[p])] = p;

  // R in the factor's order, and the columns each of its rows touches.
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(total, total);
  std::vector<std::vector<Eigen::Index>> touched(static_cast<std::size_t>(total));
  std::vector<unsigned char> mark(static_cast<std::size_t>(total), 0);
  std::vector<Eigen::Index> cols;
  for (const auto& block : blocks) {
    // The block's columns and, closed over, the columns of the factor rows
    // they meet: the merge touches nothing else.
    cols.clear();
    auto add = [&](Eigen::Index p) {
      if (!mark[static_cast<std::size_t>(p)]) {
        mark[static_cast<std::size_t>(p)] = 1;
        cols.push_back(p);
      }
    };
    for (Eigen::Index j : block.columns) add(position[static_cast<std::size_t>(j)]);
    for (Eigen::Index j = 0; j < c; ++j) add(k + j);
    for (std::size_t q = 0; q < cols.size(); ++q)
      for (Eigen::Index p : touched[static_cast<std::size_t>(cols[q])]) add(p);
    std::sort(cols.begin(), cols.end());
    const auto w = static_cast<Eigen::Index>(cols.size());
    Eigen::MatrixXd stacked(w + block.count, w);
    stacked.topRows(w) = R(cols, cols);
    for (Eigen::Index q = 0; q < w; ++q) {
      const Eigen::Index j = order[cols[static_cast<std::size_t>(q)]];
      stacked.col(q).tail(block.count) = j < k ? X.col(j).segment(block.first, block.count)
                                               : Y.col(j - k).segment(block.first, block.count);
    }
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(stacked);
    const Eigen::Index h = std::min(w, stacked.rows());
    Eigen::MatrixXd merged = Eigen::MatrixXd::Zero(w, w);
    merged.topRows(h) = qr.matrixQR().topRows(h).triangularView<Eigen::Upper>();
    R(cols, cols) = merged;
    for (Eigen::Index q = 0; q < w; ++q)
      touched[static_cast<std::size_t>(cols[static_cast<std::size_t>(q)])].assign(cols.begin() + q,
                                                                                  cols.end());
    for (Eigen::Index p : cols) mark[static_cast<std::size_t>(p)] = 0;
  }
  // Back to the original column order (the rows stay in the factor's order).
  Eigen::MatrixXd T(total, total);
  for (Eigen::Index p = 0; p < total; ++p) T.col(order[static_cast<std::size_t>(p)]) = R.col(p);
  return T;
}

}  // namespace contactid::solve_detail
