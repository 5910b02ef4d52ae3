#include "contactid/window/sliding_window.hpp"

#include <algorithm>
#include <stdexcept>

namespace contactid::window {

void SlidingWindowQR::BlockRows::clear() {
  values.clear();
  kinds.clear();
  sample_begin.clear();
}

SlidingWindowQR::SlidingWindowQR(Eigen::Index unknowns, std::size_t window, bool track_kinds)
    : unknowns_(unknowns),
      window_(window),
      track_kinds_(track_kinds),
      block_size_(std::max<std::size_t>(1, window / 2)),
      prefix_(unknowns),
      ext_(unknowns),
      merged_(unknowns) {
  if (window == 0) throw std::invalid_argument("SlidingWindowQR: a window of 0 samples");
  for (std::size_t p = 0; p < 2; ++p) {
    suffixes_[p].assign(block_size_, RowFactor(unknowns));
    rows_[p].sample_begin.reserve(block_size_);
    rows_[p].kinds.reserve(block_size_ * 4);
    rows_[p].values.reserve(block_size_ * 4 * static_cast<std::size_t>(unknowns + 1));
  }
}

void SlidingWindowQR::start_block(std::size_t block) {
  if (block > 0) ext_ = prefix_;  // the block that just ended, whole
  prefix_.clear();
  rows_[block % 2].clear();  // block - 2's: its suffixes were built during block - 1
}

void SlidingWindowQR::build_suffix(std::size_t block, std::size_t sample) {
  const BlockRows& rows = rows_[block % 2];
  std::vector<RowFactor>& suffix = suffixes_[block % 2];
  RowFactor& f = suffix[sample];
  if (sample + 1 == block_size_)
    f.clear();
  else
    f = suffix[sample + 1];
  const auto n = static_cast<std::size_t>(unknowns_ + 1);
  const std::size_t end =
      sample + 1 < block_size_ ? rows.sample_begin[sample + 1] : rows.kinds.size();
  const std::size_t begin = rows.sample_begin[sample];
  f.add_row_block(std::span<const double>(rows.values.data() + begin * n, (end - begin) * n),
                  std::span<const int>(rows.kinds.data() + begin, end - begin));
  rows_rotated_ += end - begin;
}

void SlidingWindowQR::push(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::VectorXd>& b, std::span<const int> kinds) {
  if (A.cols() != unknowns_ || A.rows() != b.size() ||
      (track_kinds_ && kinds.size() != static_cast<std::size_t>(b.size())))
    throw std::invalid_argument("SlidingWindowQR::push: rows of A, b and kinds do not match");
  const std::size_t block = pushed_ / block_size_, at = pushed_ % block_size_;
  if (at == 0) start_block(block);
  rows_rotated_ = 0;
  BlockRows& rows = rows_[block % 2];
  const auto n = static_cast<std::size_t>(unknowns_ + 1);
  const std::size_t begin = rows.kinds.size();
  rows.sample_begin.push_back(begin);
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const std::size_t first = rows.values.size();
    rows.values.resize(first + n);
    for (Eigen::Index j = 0; j < unknowns_; ++j)
      rows.values[first + static_cast<std::size_t>(j)] = A(i, j);
    rows.values[first + n - 1] = b(i);
    rows.kinds.push_back(track_kinds_ ? kinds[static_cast<std::size_t>(i)] : -1);
  }
  const auto m = static_cast<std::size_t>(A.rows());
  const std::span<const double> sample_rows(rows.values.data() + begin * n, m * n);
  const std::span<const int> sample_kinds(rows.kinds.data() + begin, m);
  prefix_.add_row_block(sample_rows, sample_kinds);
  if (block > 0) ext_.add_row_block(sample_rows, sample_kinds);
  rows_rotated_ += static_cast<std::size_t>(A.rows()) * (block > 0 ? 2 : 1);
  // Newest first, one per push: block - 1's last suffix at this block's
  // first push, its whole factor at the last.
  if (block > 0) build_suffix(block - 1, block_size_ - 1 - at);
  ++pushed_;
}

const RowFactor& SlidingWindowQR::current() {
  if (pushed_ == 0) {
    merged_.clear();
    return merged_;
  }
  const std::size_t newest = pushed_ - 1, oldest = pushed_ - samples();
  const std::size_t block = newest / block_size_;
  if (oldest >= block * block_size_) return prefix_;     // a window of 1 sample
  if (oldest == (block - 1) * block_size_) return ext_;  // block - 1 whole, then the prefix
  // block_size_ <= window / 2 puts the oldest sample in block - 2.
  merged_ = suffixes_[(block - 2) % 2][oldest - (block - 2) * block_size_];
  merged_.merge(ext_);
  return merged_;
}

}  // namespace contactid::window
