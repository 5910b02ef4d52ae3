#include "contactid/window/row_factor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace contactid::window {

void KindMoments::add(double value) {
  count += 1.0;
  const double delta = value - mean;
  mean += delta / count;
  m2 += delta * (value - mean);
}

void KindMoments::merge(const KindMoments& other) {
  if (other.count == 0.0) return;
  if (count == 0.0) {
    *this = other;
    return;
  }
  const double total = count + other.count;
  const double delta = other.mean - mean;
  mean += delta * (other.count / total);
  m2 += other.m2 + delta * delta * (count * other.count / total);
  count = total;
}

RowFactor::RowFactor(Eigen::Index unknowns) : unknowns_(unknowns) {
  if (unknowns < 0 || unknowns > kMaxUnknowns)
    throw std::invalid_argument("RowFactor: " + std::to_string(unknowns) + " unknowns, at most " +
                                std::to_string(kMaxUnknowns));
  triangle_.setZero(unknowns + 1, unknowns + 1);
}

RowFactor::RowFactor(const RowFactor& other)
    : unknowns_(other.unknowns_),
      rows_(other.rows_),
      triangle_(other.triangle_),
      kinds_used_(other.kinds_used_) {
  std::copy_n(other.kinds_.begin(), other.kinds_used_, kinds_.begin());
}

RowFactor& RowFactor::operator=(const RowFactor& other) {
  if (this == &other) return *this;
  unknowns_ = other.unknowns_;
  rows_ = other.rows_;
  triangle_ = other.triangle_;
  std::copy_n(other.kinds_.begin(), other.kinds_used_, kinds_.begin());
  // Kinds beyond the ones in use stay empty, as kind() promises.
  for (int k = other.kinds_used_; k < kinds_used_; ++k)
    kinds_[static_cast<std::size_t>(k)] = KindMoments{};
  kinds_used_ = other.kinds_used_;
  return *this;
}

void RowFactor::clear() {
  rows_ = 0;
  triangle_.setZero();
  for (int k = 0; k < kinds_used_; ++k) kinds_[static_cast<std::size_t>(k)] = KindMoments{};
  kinds_used_ = 0;
}

void RowFactor::reflect_in(double* block, Eigen::Index m, Eigen::Index first) {
  const Eigen::Index n = unknowns_ + 1;
  const bool triangular = first >= 0;
  for (Eigen::Index j = triangular ? first : 0; j < n; ++j) {
    // Rows of the block that can be nonzero in column j: all of a dense
    // block, rows 0..j - first of a triangle (row i of one is zero before
    // column first + i, and the reflections keep it so).
    const Eigen::Index active = triangular ? std::min(m, j - first + 1) : m;
    double sigma = 0.0;
    for (Eigen::Index i = 0; i < active; ++i) sigma += block[i * n + j] * block[i * n + j];
    if (sigma == 0.0) continue;
    double* t = &triangle_(j, 0);
    const double alpha = t[j];
    const double mu = std::sqrt(alpha * alpha + sigma);
    // The reflection H = I - v v^T / (mu (mu + |alpha|)), v = [alpha +
    // sign(alpha) mu; the block's column j], maps [alpha; column j] to
    // -sign(alpha) mu e_1 without cancellation. Row j of the triangle is
    // then negated, so that the diagonal stays >= 0 (the triangle is then the
    // unique one of its rows), which turns its update into (alpha t_l +
    // c . b_l) / mu: for a single row the Givens rotation's c t_l + s b_l, so
    // the triangle's entries keep the rotation's relative accuracy.
    const double sign = alpha < 0.0 ? -1.0 : 1.0;
    const double v0 = alpha + sign * mu;
    const double scale = 1.0 / (mu * (mu + std::abs(alpha)));  // one division on the serial path
    const double inverse_mu = scale * (mu + std::abs(alpha));
    t[j] = mu;
    // The zero rows a triangle's merge leaves out (merge) still count here,
    // so that the merge gives the whole triangle's result to the bit.
    const Eigen::Index rows_in_column = triangular ? j + 1 : m;
    if (rows_in_column == 1) {
      // One row: the Givens rotation, whose row update c b_l - s t_l keeps
      // the row's relative accuracy where b_l - f c would cancel (a row
      // much larger than the triangle's).
      const double r = block[j];
      for (Eigen::Index l = j + 1; l < n; ++l) {
        const double tl = t[l], bl = block[l];
        t[l] = (alpha * tl + r * bl) * inverse_mu;
        block[l] = (alpha * bl - r * tl) * inverse_mu;
      }
      continue;
    }
    for (Eigen::Index l = j + 1; l < n; ++l) {
      double dot = 0.0;
      for (Eigen::Index i = 0; i < active; ++i) dot += block[i * n + j] * block[i * n + l];
      const double f = (v0 * t[l] + dot) * scale;
      t[l] = (alpha * t[l] + dot) * inverse_mu;
      for (Eigen::Index i = 0; i < active; ++i) block[i * n + l] -= f * block[i * n + j];
    }
  }
}

void RowFactor::add_row(std::span<const double> row_with_b, int kind) {
  add_row_block(row_with_b, std::span<const int>(&kind, 1));
}

void RowFactor::add_row_block(std::span<const double> rows_with_b, std::span<const int> kinds) {
  const auto n = static_cast<std::size_t>(unknowns_ + 1);
  if (rows_with_b.size() != kinds.size() * n)
    throw std::invalid_argument("RowFactor::add_row_block: " + std::to_string(rows_with_b.size()) +
                                " values for " + std::to_string(kinds.size()) + " rows of " +
                                std::to_string(unknowns_) + " unknowns and b");
  for (const int kind : kinds)
    if (kind >= kMaxRowKinds)
      throw std::invalid_argument("RowFactor::add_row_block: row kind " + std::to_string(kind) +
                                  " outside [0, " + std::to_string(kMaxRowKinds) + ")");
  // In chunks of the stack buffer's rows: one reflection per column and chunk.
  std::array<double, kBlockRows*(kMaxUnknowns + 1)> block{};
  for (std::size_t first = 0; first < kinds.size(); first += kBlockRows) {
    const std::size_t m = std::min<std::size_t>(kBlockRows, kinds.size() - first);
    std::copy_n(rows_with_b.begin() + static_cast<std::ptrdiff_t>(first * n), m * n, block.begin());
    reflect_in(block.data(), static_cast<Eigen::Index>(m), -1);
  }
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const int kind = kinds[i];
    if (kind < 0) continue;
    kinds_[static_cast<std::size_t>(kind)].add(rows_with_b[i * n + n - 1]);
    if (kind >= kinds_used_) kinds_used_ = kind + 1;
  }
  rows_ += kinds.size();
}

void RowFactor::add_rows(const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& b, std::span<const int> kinds) {
  if (A.cols() != unknowns_ || A.rows() != b.size() ||
      (!kinds.empty() && kinds.size() != static_cast<std::size_t>(b.size())))
    throw std::invalid_argument("RowFactor::add_rows: rows of A, b and kinds do not match");
  const auto n = static_cast<std::size_t>(unknowns_ + 1);
  std::array<double, kBlockRows*(kMaxUnknowns + 1)> rows{};
  std::array<int, kBlockRows> row_kinds{};
  for (Eigen::Index first = 0; first < A.rows(); first += kBlockRows) {
    const auto m = static_cast<std::size_t>(std::min<Eigen::Index>(kBlockRows, A.rows() - first));
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Index r = first + static_cast<Eigen::Index>(i);
      for (Eigen::Index j = 0; j < unknowns_; ++j)
        rows[i * n + static_cast<std::size_t>(j)] = A(r, j);
      rows[i * n + n - 1] = b(r);
      row_kinds[i] = kinds.empty() ? -1 : kinds[static_cast<std::size_t>(r)];
    }
    add_row_block(std::span<const double>(rows.data(), m * n),
                  std::span<const int>(row_kinds.data(), m));
  }
}

void RowFactor::merge(const RowFactor& other) {
  if (other.unknowns_ != unknowns_)
    throw std::invalid_argument("RowFactor::merge: different numbers of unknowns");
  const Eigen::Index n = unknowns_ + 1;
  // The other triangle's rows from its first nonzero one, as one triangular
  // block. Zero rows would add exact zeros to every sum and stay zero, so
  // leaving them out changes no bit; a factor of prior rows on the last
  // unknowns only (the stream's fixed globals) has all but those zero.
  Eigen::Index first = 0;
  while (first < n && (other.triangle_.row(first).tail(n - first).array() == 0.0).all()) ++first;
  std::array<double, (kMaxUnknowns + 1) * (kMaxUnknowns + 1)> block{};
  for (Eigen::Index i = first; i < n; ++i)
    for (Eigen::Index l = i; l < n; ++l)
      block[static_cast<std::size_t>((i - first) * n + l)] = other.triangle_(i, l);
  if (first < n) reflect_in(block.data(), n - first, first);
  for (int k = 0; k < other.kinds_used_; ++k)
    kinds_[static_cast<std::size_t>(k)].merge(other.kinds_[static_cast<std::size_t>(k)]);
  if (other.kinds_used_ > kinds_used_) kinds_used_ = other.kinds_used_;
  rows_ += other.rows_;
}

double RowFactor::centred_total_sum_of_squares() const {
  double sst = 0.0;
  for (int k = 0; k < kinds_used_; ++k) sst += kinds_[static_cast<std::size_t>(k)].m2;
  return sst;
}

}  // namespace contactid::window
