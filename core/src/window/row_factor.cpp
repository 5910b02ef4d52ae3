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

void RowFactor::clear() {
  rows_ = 0;
  triangle_.setZero();
  for (int k = 0; k < kinds_used_; ++k) kinds_[static_cast<std::size_t>(k)] = KindMoments{};
  kinds_used_ = 0;
}

void RowFactor::rotate_in(double* row, Eigen::Index first) {
  const Eigen::Index n = unknowns_ + 1;
  for (Eigen::Index j = first; j < n; ++j) {
    const double r = row[j];
    if (r == 0.0) continue;
    double* t = &triangle_(j, 0);
    const double d = t[j];
    const double rho = std::sqrt(d * d + r * r);
    const double inverse = 1.0 / rho;  // one division on the serial path, not two
    const double c = d * inverse, s = r * inverse;
    t[j] = rho;
    for (Eigen::Index l = j + 1; l < n; ++l) {
      const double tl = t[l], rl = row[l];
      t[l] = c * tl + s * rl;
      row[l] = c * rl - s * tl;
    }
  }
}

void RowFactor::add_row(std::span<const double> row_with_b, int kind) {
  if (row_with_b.size() != static_cast<std::size_t>(unknowns_ + 1))
    throw std::invalid_argument("RowFactor::add_row: " + std::to_string(row_with_b.size()) +
                                " values for " + std::to_string(unknowns_) + " unknowns and b");
  if (kind >= kMaxRowKinds)
    throw std::invalid_argument("RowFactor::add_row: row kind " + std::to_string(kind) +
                                " outside [0, " + std::to_string(kMaxRowKinds) + ")");
  std::array<double, kMaxUnknowns + 1> row{};
  std::copy(row_with_b.begin(), row_with_b.end(), row.begin());
  rotate_in(row.data(), 0);
  if (kind >= 0) {
    kinds_[static_cast<std::size_t>(kind)].add(row_with_b.back());
    if (kind >= kinds_used_) kinds_used_ = kind + 1;
  }
  ++rows_;
}

void RowFactor::add_rows(const Eigen::Ref<const Eigen::MatrixXd>& A,
                         const Eigen::Ref<const Eigen::VectorXd>& b, std::span<const int> kinds) {
  if (A.cols() != unknowns_ || A.rows() != b.size() ||
      (!kinds.empty() && kinds.size() != static_cast<std::size_t>(b.size())))
    throw std::invalid_argument("RowFactor::add_rows: rows of A, b and kinds do not match");
  const auto n = static_cast<std::size_t>(unknowns_ + 1);
  std::array<double, kMaxUnknowns + 1> row{};
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    for (Eigen::Index j = 0; j < unknowns_; ++j) row[static_cast<std::size_t>(j)] = A(i, j);
    row[n - 1] = b(i);
    add_row(std::span<const double>(row.data(), n),
            kinds.empty() ? -1 : kinds[static_cast<std::size_t>(i)]);
  }
}

void RowFactor::merge(const RowFactor& other) {
  if (other.unknowns_ != unknowns_)
    throw std::invalid_argument("RowFactor::merge: different numbers of unknowns");
  const Eigen::Index n = unknowns_ + 1;
  std::array<double, kMaxUnknowns + 1> row{};
  // Row j of a triangle is zero before column j; a row of zeros adds nothing.
  for (Eigen::Index j = 0; j < n; ++j) {
    bool any = false;
    for (Eigen::Index l = j; l < n; ++l) {
      row[static_cast<std::size_t>(l)] = other.triangle_(j, l);
      any = any || row[static_cast<std::size_t>(l)] != 0.0;
    }
    if (any) rotate_in(row.data(), j);
  }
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
