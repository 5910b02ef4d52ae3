#include "contactid/window/sliding_window.hpp"

#include <stdexcept>

namespace contactid::window {

SlidingWindowQR::SlidingWindowQR(Eigen::Index unknowns, std::size_t window, bool track_kinds)
    : unknowns_(unknowns),
      window_(window),
      track_kinds_(track_kinds),
      front_(window, RowFactor(unknowns)),
      back_(unknowns),
      merged_(unknowns) {
  if (window == 0) throw std::invalid_argument("SlidingWindowQR: a window of 0 samples");
  back_row_begin_.reserve(window);
  back_kinds_.reserve(window * 4);
  back_rows_.reserve(window * 4 * static_cast<std::size_t>(unknowns + 1));
}

void SlidingWindowQR::push(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::VectorXd>& b, std::span<const int> kinds) {
  if (A.cols() != unknowns_ || A.rows() != b.size() ||
      (track_kinds_ && kinds.size() != static_cast<std::size_t>(b.size())))
    throw std::invalid_argument("SlidingWindowQR::push: rows of A, b and kinds do not match");
  if (full()) drop_oldest();
  const auto n = static_cast<std::size_t>(unknowns_ + 1);
  back_row_begin_.push_back(back_kinds_.size());
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const std::size_t at = back_rows_.size();
    back_rows_.resize(at + n);
    for (Eigen::Index j = 0; j < unknowns_; ++j)
      back_rows_[at + static_cast<std::size_t>(j)] = A(i, j);
    back_rows_[at + n - 1] = b(i);
    const int kind = track_kinds_ ? kinds[static_cast<std::size_t>(i)] : -1;
    back_kinds_.push_back(kind);
    back_.add_row(std::span<const double>(back_rows_.data() + at, n), kind);
  }
}

void SlidingWindowQR::drop_oldest() {
  if (front_size() == 0) flip();
  ++front_begin_;
}

void SlidingWindowQR::flip() {
  const std::size_t count = back_samples();
  const auto n = static_cast<std::size_t>(unknowns_ + 1);
  // Newest first: front_[i] = sample i's rows merged into front_[i + 1].
  for (std::size_t s = count; s-- > 0;) {
    RowFactor& f = front_[s];
    if (s + 1 == count)
      f.clear();
    else
      f = front_[s + 1];
    const std::size_t end = s + 1 < count ? back_row_begin_[s + 1] : back_kinds_.size();
    for (std::size_t r = back_row_begin_[s]; r < end; ++r)
      f.add_row(std::span<const double>(back_rows_.data() + r * n, n), back_kinds_[r]);
  }
  front_begin_ = 0;
  front_end_ = count;
  back_rows_.clear();
  back_kinds_.clear();
  back_row_begin_.clear();
  back_.clear();
}

const RowFactor& SlidingWindowQR::current() {
  if (back_samples() == 0) {
    if (front_size() == 0) {
      merged_.clear();
      return merged_;
    }
    return front_[front_begin_];
  }
  if (front_size() == 0) return back_;
  merged_ = front_[front_begin_];
  // Few back rows: rotating them in is cheaper than merging the back triangle.
  const auto n = static_cast<std::size_t>(unknowns_ + 1);
  if (back_kinds_.size() < n) {
    for (std::size_t r = 0; r < back_kinds_.size(); ++r)
      merged_.add_row(std::span<const double>(back_rows_.data() + r * n, n), back_kinds_[r]);
  } else {
    merged_.merge(back_);
  }
  return merged_;
}

}  // namespace contactid::window
