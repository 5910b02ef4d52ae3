#include "window_fits.hpp"

#include <algorithm>
#include <cmath>

#include "contactid/window/window_fit.hpp"

namespace contactid::scoring {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::pair<Eigen::Index, Eigen::Index> rows_of_window(std::span<const Eigen::Index> offset,
                                                     std::size_t start, std::size_t W) {
  return {offset[start], offset[start + W] - offset[start]};
}

// R^2 = 1 - SSR / SST with SST about the mean of each row kind.
double centred_r2_of(const Eigen::Ref<const Eigen::VectorXd>& b,
                     const Eigen::Ref<const Eigen::VectorXd>& e, std::span<const int> kinds,
                     Eigen::Index first_row) {
  std::vector<std::pair<double, int>> sums;
  auto slot = [&](int kind) -> std::pair<double, int>& {
    if (static_cast<std::size_t>(kind) >= sums.size())
      sums.resize(static_cast<std::size_t>(kind) + 1, {0.0, 0});
    return sums[static_cast<std::size_t>(kind)];
  };
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    auto& s = slot(kinds[static_cast<std::size_t>(first_row + i)]);
    s.first += b(i);
    s.second += 1;
  }
  double sst = 0.0;
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    const auto& s = slot(kinds[static_cast<std::size_t>(first_row + i)]);
    const double d = b(i) - s.first / s.second;
    sst += d * d;
  }
  return sst > 0.0 ? 1.0 - e.squaredNorm() / sst : kNaN;
}

// Whether a bounded factor holds these rows (else: from scratch).
bool factor_holds(Eigen::Index columns, std::span<const int> row_kind) {
  if (columns > window::kMaxUnknowns) return false;
  return std::all_of(row_kind.begin(), row_kind.end(),
                     [](int kind) { return kind >= 0 && kind < window::kMaxRowKinds; });
}

}  // namespace

std::vector<window::RowsFit> fit_windows(const WindowRows& rows,
                                         std::span<const std::size_t> starts, std::size_t W,
                                         bool with_condition, bool incremental) {
  const Eigen::Index k = rows.A.cols(), np = rows.prior.rows();
  std::vector<window::RowsFit> fits(starts.size());
  if (!incremental || !factor_holds(k, {})) {
    Eigen::MatrixXd Ab;
    Eigen::VectorXd bb;
    for (std::size_t j = 0; j < starts.size(); ++j) {
      const auto [r0, m] = rows_of_window(rows.offset, starts[j], W);
      if (np == 0) {
        fits[j] = window::fit_rows(rows.A.middleRows(r0, m), rows.b.segment(r0, m), with_condition);
        continue;
      }
      Ab.resize(m + np, k);
      Ab << rows.A.middleRows(r0, m), rows.prior;
      bb.resize(m + np);
      bb << rows.b.segment(r0, m), Eigen::VectorXd::Zero(np);
      fits[j] = window::fit_rows(Ab, bb, with_condition);
    }
    return fits;
  }
  window::RowFactor prior_rows(k), with_prior(k);
  if (np > 0) prior_rows.add_rows(rows.prior, Eigen::VectorXd::Zero(np), {});
  std::size_t next = 0;  // the windows come in the order of starts
  auto fit_one = [&](std::size_t, const window::RowFactor& factor) {
    window::RowsFit& fit = fits[next++];
    // fit_rows' cases, which the factor's fit does not have.
    if (factor.rows() == 0 && np == 0) {
      fit.x = Eigen::VectorXd::Zero(k);
      fit.condition = std::numeric_limits<double>::infinity();
      return;
    }
    const window::RowFactor* whole = &factor;
    if (np > 0) {
      with_prior = factor;
      with_prior.merge(prior_rows);
      whole = &with_prior;
    }
    const window::WindowFit w = window::fit_window(*whole, window::kRankThreshold, with_condition);
    fit.x = w.x;
    fit.chi2 = w.chi2;
    fit.rank = w.rank;
    if (with_condition) fit.condition = w.condition;  // 1 when k is 0, as fit_rows
  };
  window::slide_windows(rows.A, rows.b, {}, rows.offset, W, starts, fit_one);
  return fits;
}

std::vector<double> window_r2(const WindowRows& rows, std::span<const int> row_kind,
                              std::span<const std::size_t> starts, std::size_t W,
                              std::span<const Eigen::VectorXd> x, bool incremental) {
  std::vector<double> r2(starts.size(), kNaN);
  if (!incremental || !factor_holds(rows.A.cols(), row_kind)) {
    for (std::size_t j = 0; j < starts.size(); ++j) {
      if (x[j].size() == 0) continue;
      const auto [r0, m] = rows_of_window(rows.offset, starts[j], W);
      r2[j] = centred_r2_of(rows.b.segment(r0, m),
                            rows.b.segment(r0, m) - rows.A.middleRows(r0, m) * x[j], row_kind, r0);
    }
    return r2;
  }
  std::size_t next = 0;
  auto r2_of = [&](std::size_t, const window::RowFactor& factor) {
    const std::size_t j = next++;
    if (x[j].size() > 0) r2[j] = window::centred_r2(factor, x[j]);
  };
  window::slide_windows(rows.A, rows.b, row_kind, rows.offset, W, starts, r2_of);
  return r2;
}

}  // namespace contactid::scoring
