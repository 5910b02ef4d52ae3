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

// Columns ordered by the last row that touches them (then latest first row
// first): the factor row of a column then only ever meets the columns of the
// rows that touched it, a segment's window constants and the globals.
std::vector<Eigen::Index> column_order(const std::vector<SystemBlock>& blocks, Eigen::Index k) {
  std::vector<Eigen::Index> first(static_cast<std::size_t>(k), -1), last(first);
  for (const auto& block : blocks)
    for (Eigen::Index j : block.columns) {
      auto& f = first[static_cast<std::size_t>(j)];
      if (f < 0) f = block.first;
      last[static_cast<std::size_t>(j)] = block.first + block.count() - 1;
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

std::vector<RowBlock> row_blocks(
    Eigen::Index m, Eigen::Index k,
    const std::function<void(Eigen::Index, std::vector<Eigen::Index>&)>& row_columns_of) {
  std::vector<RowBlock> blocks;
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
    row_columns_of(i, row_columns);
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

Eigen::MatrixXd block_cross(const BlockSystem& system, BlockPart X, BlockPart Y) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(system.cols, system.cols);
  for (const auto& block : system.blocks)
    out(block.columns, block.columns) += (block.*X).transpose() * (block.*Y);
  return out;
}

Eigen::MatrixXd block_gram_of_difference(const BlockSystem& system) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(system.cols, system.cols);
  for (const auto& block : system.blocks) {
    const Eigen::MatrixXd D = block.A - block.Z;
    out(block.columns, block.columns) += D.transpose() * D;
  }
  return out;
}

Eigen::MatrixXd block_cross_dense(const BlockSystem& system, BlockPart X,
                                  const Eigen::MatrixXd& Y) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(system.cols, Y.cols());
  for (const auto& block : system.blocks)
    out(block.columns, Eigen::all) +=
        (block.*X).transpose() * Y.middleRows(block.first, block.count());
  return out;
}

Eigen::MatrixXd triangular_factor(const BlockSystem& system, const Eigen::MatrixXd& Y) {
  const auto& blocks = system.blocks;
  const Eigen::Index k = system.cols, c = Y.cols(), total = k + c;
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
  // within[j]: where column j stands in the current block's columns, or -1.
  std::vector<Eigen::Index> within(static_cast<std::size_t>(k), -1);
  for (const auto& block : blocks) {
    const Eigen::Index count = block.count();
    for (std::size_t q = 0; q < block.columns.size(); ++q)
      within[static_cast<std::size_t>(block.columns[q])] = static_cast<Eigen::Index>(q);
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
    Eigen::MatrixXd stacked(w + count, w);
    stacked.topRows(w) = R(cols, cols);
    for (Eigen::Index q = 0; q < w; ++q) {
      // A column of the factor rows met but not of the block's rows is zero there.
      const Eigen::Index j = order[cols[static_cast<std::size_t>(q)]];
      if (j >= k)
        stacked.col(q).tail(count) = Y.col(j - k).segment(block.first, count);
      else if (within[static_cast<std::size_t>(j)] >= 0)
        stacked.col(q).tail(count) = block.A.col(within[static_cast<std::size_t>(j)]);
      else
        stacked.col(q).tail(count).setZero();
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
    for (Eigen::Index j : block.columns) within[static_cast<std::size_t>(j)] = -1;
  }
  // Back to the original column order (the rows stay in the factor's order).
  Eigen::MatrixXd T(total, total);
  for (Eigen::Index p = 0; p < total; ++p) T.col(order[static_cast<std::size_t>(p)]) = R.col(p);
  return T;
}

}  // namespace contactid::solve_detail
