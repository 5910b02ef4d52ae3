#include "contactid/solve/block_system.hpp"

#include <algorithm>
#include <stdexcept>

#include "row_blocks.hpp"

namespace contactid {
namespace {

bool touches(double a) { return !(a == 0.0); }  // NaN counts as touched

// Keeps the entries that touch their column (A or Z not zero).
void drop_untouched(RowEntries& row, bool instruments) {
  std::size_t kept = 0;
  for (std::size_t q = 0; q < row.columns.size(); ++q) {
    if (!touches(row.a[q]) && !(instruments && touches(row.z[q]))) continue;
    row.columns[kept] = row.columns[q];
    row.a[kept] = row.a[q];
    if (instruments) row.z[kept] = row.z[q];
    ++kept;
  }
  row.columns.resize(kept);
  row.a.resize(kept);
  if (instruments) row.z.resize(kept);
}

}  // namespace

void assemble_blocks(BlockSystem& system,
                     const std::function<void(Eigen::Index, RowEntries&)>& entries) {
  const Eigen::Index m = system.rows(), k = system.cols;
  const bool with_z = system.instruments;
  RowEntries row;
  auto row_of = [&](Eigen::Index i) {
    row.columns.clear();
    row.a.clear();
    row.z.clear();
    entries(i, row);
    if (row.a.size() != row.columns.size() || (with_z && row.z.size() != row.columns.size()))
      throw std::logic_error("assemble_blocks: a row's values do not match its columns");
    drop_untouched(row, with_z);
  };
  const auto pattern =
      solve_detail::row_blocks(m, k, [&](Eigen::Index i, std::vector<Eigen::Index>& columns) {
        row_of(i);
        columns.insert(columns.end(), row.columns.begin(), row.columns.end());
      });
  system.blocks.clear();
  system.blocks.reserve(pattern.size());
  std::vector<Eigen::Index> within(static_cast<std::size_t>(k), -1);
  for (const auto& p : pattern) {
    SystemBlock block;
    block.first = p.first;
    block.columns = p.columns;
    const auto w = static_cast<Eigen::Index>(p.columns.size());
    block.A = Eigen::MatrixXd::Zero(p.count, w);
    if (with_z) block.Z = Eigen::MatrixXd::Zero(p.count, w);
    for (Eigen::Index q = 0; q < w; ++q)
      within[static_cast<std::size_t>(p.columns[static_cast<std::size_t>(q)])] = q;
    for (Eigen::Index r = 0; r < p.count; ++r) {
      row_of(p.first + r);
      for (std::size_t e = 0; e < row.columns.size(); ++e) {
        const Eigen::Index q = within[static_cast<std::size_t>(row.columns[e])];
        block.A(r, q) = row.a[e];
        if (with_z) block.Z(r, q) = row.z[e];
      }
    }
    for (Eigen::Index j : p.columns) within[static_cast<std::size_t>(j)] = -1;
    system.blocks.push_back(std::move(block));
  }
}

BlockSystem block_system(const LinearSystem& dense) {
  BlockSystem out;
  out.cols = dense.cols();
  out.b = dense.b;
  out.row_kind = dense.row_kind;
  out.row_sample = dense.row_sample;
  out.unknowns = dense.unknowns;
  out.instruments =
      dense.Z.rows() == dense.A.rows() && dense.Z.cols() == dense.A.cols() && dense.A.rows() > 0;
  if (dense.b.size() != dense.A.rows())
    throw std::invalid_argument("block_system: b and A have different numbers of rows");
  assemble_blocks(out, [&](Eigen::Index i, RowEntries& row) {
    for (Eigen::Index j = 0; j < dense.cols(); ++j) {
      row.columns.push_back(j);
      row.a.push_back(dense.A(i, j));
      if (out.instruments) row.z.push_back(dense.Z(i, j));
    }
  });
  return out;
}

LinearSystem dense_system(const BlockSystem& system) {
  LinearSystem out;
  out.A = Eigen::MatrixXd::Zero(system.rows(), system.cols);
  if (system.instruments) out.Z = Eigen::MatrixXd::Zero(system.rows(), system.cols);
  for (const auto& block : system.blocks) {
    const auto rows = Eigen::seqN(block.first, block.count());
    out.A(rows, block.columns) = block.A;
    if (system.instruments) out.Z(rows, block.columns) = block.Z;
  }
  out.b = system.b;
  out.row_kind = system.row_kind;
  out.row_sample = system.row_sample;
  out.unknowns = system.unknowns;
  return out;
}

BlockSystem with_columns(const BlockSystem& system, std::span<const Eigen::Index> keep) {
  if (!std::is_sorted(keep.begin(), keep.end()) ||
      std::adjacent_find(keep.begin(), keep.end()) != keep.end() ||
      (!keep.empty() && (keep.front() < 0 || keep.back() >= system.cols)))
    throw std::invalid_argument("with_columns: the columns must be ascending, distinct, in range");
  BlockSystem out;
  out.cols = static_cast<Eigen::Index>(keep.size());
  out.b = system.b;
  out.row_kind = system.row_kind;
  out.row_sample = system.row_sample;
  out.instruments = system.instruments;
  std::vector<Eigen::Index> new_index(static_cast<std::size_t>(system.cols), -1);
  for (std::size_t q = 0; q < keep.size(); ++q) {
    new_index[static_cast<std::size_t>(keep[q])] = static_cast<Eigen::Index>(q);
    if (!system.unknowns.empty())
      out.unknowns.push_back(system.unknowns[static_cast<std::size_t>(keep[q])]);
  }
  // Rows are read in order, so the block holding row i is found by walking on.
  std::size_t at = 0;
  assemble_blocks(out, [&](Eigen::Index i, RowEntries& row) {
    if (at < system.blocks.size() && i < system.blocks[at].first) at = 0;
    while (i >= system.blocks[at].first + system.blocks[at].count()) ++at;
    const SystemBlock& block = system.blocks[at];
    const Eigen::Index r = i - block.first;
    for (std::size_t q = 0; q < block.columns.size(); ++q) {
      const Eigen::Index j = new_index[static_cast<std::size_t>(block.columns[q])];
      if (j < 0) continue;
      row.columns.push_back(j);
      row.a.push_back(block.A(r, static_cast<Eigen::Index>(q)));
      if (out.instruments) row.z.push_back(block.Z(r, static_cast<Eigen::Index>(q)));
    }
  });
  return out;
}

Eigen::MatrixXd dense_columns(const BlockSystem& system, std::span<const Eigen::Index> cols) {
  Eigen::MatrixXd out =
      Eigen::MatrixXd::Zero(system.rows(), static_cast<Eigen::Index>(cols.size()));
  for (const auto& block : system.blocks)
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const auto it = std::lower_bound(block.columns.begin(), block.columns.end(), cols[c]);
      if (it == block.columns.end() || *it != cols[c]) continue;
      out.col(static_cast<Eigen::Index>(c)).segment(block.first, block.count()) =
          block.A.col(it - block.columns.begin());
    }
  return out;
}

Eigen::VectorXd times(const BlockSystem& system, const Eigen::VectorXd& x) {
  if (x.size() != system.cols)
    throw std::invalid_argument("times: x has the wrong number of unknowns");
  Eigen::VectorXd out(system.rows());
  for (const auto& block : system.blocks)
    out.segment(block.first, block.count()).noalias() = block.A * x(block.columns);
  return out;
}

}  // namespace contactid
