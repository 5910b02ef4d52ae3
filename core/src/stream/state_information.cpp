#include "contactid/stream/state_information.hpp"

#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <vector>

#include "contactid/window/window_fit.hpp"

namespace contactid::stream {

StateInformation::StateInformation(std::size_t globals, std::size_t locals,
                                   const std::map<std::size_t, std::pair<double, double>>& prior)
    : globals_(globals),
      locals_(locals),
      accumulated_(static_cast<Eigen::Index>(globals)),
      segment_(static_cast<Eigen::Index>(globals + locals)) {
  std::vector<double> row(globals + 1);
  for (const auto& [j, vs] : prior) {
    const auto [value, std] = vs;
    if (j >= globals || !(std > 0.0) || !std::isfinite(std) || !std::isfinite(value)) continue;
    std::fill(row.begin(), row.end(), 0.0);
    row[j] = 1.0 / std;
    row[globals] = value / std;
    accumulated_.add_row(row, -1);
  }
}

void StateInformation::add(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  if (A.rows() == 0) return;
  std::array<double, window::kMaxUnknowns + 1> row{};
  const std::size_t k = globals_ + locals_;
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    for (std::size_t j = 0; j < locals_; ++j)
      row[j] = A(r, static_cast<Eigen::Index>(globals_ + j));
    for (std::size_t j = 0; j < globals_; ++j)
      row[locals_ + j] = A(r, static_cast<Eigen::Index>(j));
    row[k] = b(r);
    segment_.add_row(std::span<const double>(row.data(), k + 1), -1);
  }
  ++samples_;
  ++open_samples_;
}

void StateInformation::add_eliminated(const window::RowFactor& segment,
                                      window::RowFactor& into) const {
  // Rows locals_ .. locals_ + globals_ of the triangle hold no local column:
  // they are the segment's information on the globals, constants fitted out.
  const window::FactorMatrix& T = segment.triangle();
  std::array<double, window::kMaxUnknowns + 1> row{};
  for (std::size_t r = locals_; r <= locals_ + globals_; ++r) {
    for (std::size_t j = 0; j <= globals_; ++j)
      row[j] = T(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(locals_ + j));
    into.add_row(std::span<const double>(row.data(), globals_ + 1), -1);
  }
}

void StateInformation::close_segment() {
  if (open_samples_ == 0) return;
  add_eliminated(segment_, accumulated_);
  segment_.clear();
  open_samples_ = 0;
  ++segments_;
}

GlobalEstimate StateInformation::estimate() const {
  GlobalEstimate out;
  out.samples = samples_;
  out.segments = segments_ + (open_samples_ > 0 ? 1 : 0);
  if (globals_ == 0) return out;
  window::RowFactor all = accumulated_;
  if (open_samples_ > 0) add_eliminated(segment_, all);
  const window::WindowFit fit = window::fit_window(all);
  out.condition = fit.condition;
  const auto g = static_cast<Eigen::Index>(globals_);
  if (fit.rank < g || !std::isfinite(fit.condition)) return out;
  const Eigen::MatrixXd R = all.triangle().topLeftCorner(g, g);
  const Eigen::MatrixXd R_inv =
      R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(g, g));
  out.value = fit.x;
  out.std = R_inv.rowwise().norm();  // sqrt(diag(R^-1 R^-T))
  out.identifiable = out.std.allFinite();
  return out;
}

}  // namespace contactid::stream
