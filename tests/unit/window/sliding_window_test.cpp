// The incremental moving window against the from-scratch per-window fit:
// small exact checks of the factor, then a 10^6-sample stream of real
// peg-in-hole rows on which the windows must agree to 1e-9 relative in the
// estimate, chi^2, R^2 and the column-scaled condition number (the estimate
// and R^2 where the window's conditioning lets double precision determine
// them to that: see Disagreement below).
#include "contactid/window/sliding_window.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <random>

#include "build_budget.hpp"
#include "contactid/window/window_fit.hpp"
#include "peg_row_stream.hpp"
#include "peg_support.hpp"
#include "window_reference.hpp"

namespace contactid {
namespace {

using window::RowFactor;
using window::SlidingWindowQR;

// Issue 5's bar is a 10^6-sample stream; the sanitizer pass runs a tenth of it.
const std::size_t kStreamSamples = test::for_this_build<std::size_t>(1'000'000, 100'000);

constexpr double kTolerance = 1e-9;

double relative(double value, double reference) {
  if (value == reference) return 0.0;  // also both infinite
  return std::abs(value - reference) / std::abs(reference);
}

TEST(RowFactor, TriangleReproducesTheGramMatrixAndTheResidual) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  const Eigen::Index m = 40, k = 5;
  Eigen::MatrixXd A(m, k);
  Eigen::VectorXd b(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < k; ++j)
      A(i, j) = n01(rng) * std::pow(10.0, static_cast<double>(j));
    b(i) = n01(rng);
  }
  RowFactor f(k);
  f.add_rows(A, b, {});
  EXPECT_EQ(f.rows(), static_cast<std::size_t>(m));
  Eigen::MatrixXd Ab(m, k + 1);
  Ab << A, b;
  const Eigen::MatrixXd T = f.triangle();
  const Eigen::MatrixXd gram = Ab.transpose() * Ab;
  EXPECT_LT((T.transpose() * T - gram).norm(), 1e-12 * gram.norm());
  EXPECT_TRUE(T.isUpperTriangular());
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  EXPECT_NEAR(window::residual_sum_of_squares(f, x), (b - A * x).squaredNorm(),
              1e-12 * b.squaredNorm());
}

TEST(RowFactor, MergingEqualsAddingTheRowsAndPoolsTheKindMoments) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  const Eigen::Index m = 30, k = 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(m, k, [&] { return n01(rng); });
  Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(m, [&] { return 5.0 + n01(rng); });
  std::vector<int> kinds(static_cast<std::size_t>(m));
  for (std::size_t i = 0; i < kinds.size(); ++i) kinds[i] = static_cast<int>(i % 3) * 2;
  RowFactor all(k), first(k), second(k);
  all.add_rows(A, b, kinds);
  first.add_rows(A.topRows(12), b.head(12), std::span<const int>(kinds).first(12));
  second.add_rows(A.bottomRows(m - 12), b.tail(m - 12), std::span<const int>(kinds).subspan(12));
  first.merge(second);
  EXPECT_EQ(first.rows(), all.rows());
  const Eigen::MatrixXd Ta = all.triangle(), Tm = first.triangle();
  EXPECT_LT((Ta.transpose() * Ta - Tm.transpose() * Tm).norm(), 1e-12 * Ta.squaredNorm());
  EXPECT_NEAR(first.centred_total_sum_of_squares(), all.centred_total_sum_of_squares(), 1e-12);
  // The same SST as the two-pass definition: about each kind's mean.
  double sst = 0.0;
  for (int kind : {0, 2, 4}) {
    double sum = 0.0, count = 0.0;
    for (std::size_t i = 0; i < kinds.size(); ++i)
      if (kinds[i] == kind) sum += b(static_cast<Eigen::Index>(i)), count += 1.0;
    for (std::size_t i = 0; i < kinds.size(); ++i)
      if (kinds[i] == kind) sst += std::pow(b(static_cast<Eigen::Index>(i)) - sum / count, 2);
  }
  EXPECT_NEAR(all.centred_total_sum_of_squares(), sst, 1e-12 * sst);
}

// Eigen's Householder R of [A b] with its rows' signs turned so that the
// diagonal is >= 0: the one triangle a factor of those rows must be.
Eigen::MatrixXd unique_triangle(const Eigen::MatrixXd& Ab) {
  Eigen::MatrixXd R = Eigen::HouseholderQR<Eigen::MatrixXd>(Ab)
                          .matrixQR()
                          .topRows(Ab.cols())
                          .triangularView<Eigen::Upper>();
  for (Eigen::Index i = 0; i < R.rows(); ++i)
    if (R(i, i) < 0.0) R.row(i) *= -1.0;
  return R;
}

// A full-rank [A b] has one upper triangle with a positive diagonal whose
// T^T T is [A b]^T [A b]: Eigen's Householder R with its rows' signs turned.
// Rows one at a time (Givens), in blocks of a sample's rows (one reflection
// per column), and two factors merged (a triangular block) must all give it,
// with graded columns and rows of mixed sizes, and kinds that do not change it.
TEST(RowFactor, RowsBlocksAndMergesGiveTheUniqueTriangle) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n01;
  for (const Eigen::Index k : {1, 3, 7, 12}) {
    const Eigen::Index m = 6 * (k + 1);
    Eigen::MatrixXd Ab(m, k + 1);
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j <= k; ++j)
        Ab(i, j) = n01(rng) * std::pow(10.0, -0.5 * static_cast<double>(j)) *
                   (i % 5 == 0 ? 1e3 : 1.0);  // every fifth row far larger
    const Eigen::MatrixXd R = unique_triangle(Ab);
    const Eigen::MatrixXd A = Ab.leftCols(k);
    const Eigen::VectorXd b = Ab.col(k);

    RowFactor by_row(k), by_block(k), first(k), second(k);
    std::vector<double> row(static_cast<std::size_t>(k + 1));
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j <= k; ++j) row[static_cast<std::size_t>(j)] = Ab(i, j);
      by_row.add_row(row, -1);
    }
    // Blocks of 1-4 rows, as samples bring them.
    for (Eigen::Index i = 0, size = 1; i < m; i += size, size = size % 4 + 1) {
      const Eigen::Index rows = std::min(size, m - i);
      std::vector<double> values;
      for (Eigen::Index r = i; r < i + rows; ++r)
        for (Eigen::Index j = 0; j <= k; ++j) values.push_back(Ab(r, j));
      const std::vector<int> kinds(static_cast<std::size_t>(rows), 1);
      by_block.add_row_block(values, kinds);
    }
    const Eigen::Index half = m / 2;
    first.add_rows(A.topRows(half), b.head(half), {});
    second.add_rows(A.bottomRows(m - half), b.tail(m - half), {});
    first.merge(second);

    for (const RowFactor* f : {&by_row, &by_block, &first}) {
      EXPECT_EQ(f->rows(), static_cast<std::size_t>(m));
      const Eigen::MatrixXd T = f->triangle();
      EXPECT_TRUE(T.isUpperTriangular());
      EXPECT_TRUE((T.diagonal().array() >= 0.0).all());
      // Entry by entry, relative to its row of R (each row is determined to
      // about eps cond relative to its own norm).
      for (Eigen::Index i = 0; i <= k; ++i)
        EXPECT_LT((T.row(i) - R.row(i)).norm(), 1e-11 * R.row(i).norm())
            << "k " << k << " row " << i;
    }
  }
}

// The stream merges a factor of prior rows on the last unknowns only into
// every window: its triangle's first rows are zero, and merge leaves them
// out. The result must still be the unique triangle of all the rows.
TEST(RowFactor, MergingAFactorWhoseFirstRowsAreZeroGivesTheUniqueTriangle) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> n01;
  for (const Eigen::Index k : {2, 5, 9}) {
    for (const Eigen::Index priors : {Eigen::Index{1}, k / 2, k}) {
      const Eigen::Index m = 3 * (k + 1);
      Eigen::MatrixXd Ab(m + priors, k + 1);
      Ab.setZero();
      for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = 0; j <= k; ++j) Ab(i, j) = n01(rng);
      // Prior rows: nonzero only in the last `priors` unknowns, b = 0.
      for (Eigen::Index i = 0; i < priors; ++i)
        for (Eigen::Index j = k - priors + i; j < k; ++j) Ab(m + i, j) = 10.0 * n01(rng);
      const Eigen::MatrixXd R = unique_triangle(Ab);

      RowFactor rows(k), prior(k);
      rows.add_rows(Ab.topRows(m).leftCols(k), Ab.topRows(m).col(k), {});
      prior.add_rows(Ab.bottomRows(priors).leftCols(k), Ab.bottomRows(priors).col(k), {});
      if (priors < k) {
        ASSERT_EQ(prior.triangle().topRows(k - priors).cwiseAbs().maxCoeff(), 0.0);
      }
      rows.merge(prior);
      EXPECT_EQ(rows.rows(), static_cast<std::size_t>(m + priors));
      const Eigen::MatrixXd T = rows.triangle();
      for (Eigen::Index i = 0; i <= k; ++i)
        EXPECT_LT((T.row(i) - R.row(i)).norm(), 1e-11 * R.row(i).norm())
            << "k " << k << " priors " << priors << " row " << i;
    }
  }
  // A factor without rows merges as nothing.
  RowFactor rows(3), empty(3);
  rows.add_rows(Eigen::MatrixXd::Identity(4, 3), Eigen::VectorXd::Ones(4), {});
  const Eigen::MatrixXd before = rows.triangle();
  rows.merge(empty);
  EXPECT_EQ(Eigen::MatrixXd(rows.triangle()), before);
}

// A copy carries only the kinds in use; copying over a factor that had more
// must leave those empty.
TEST(RowFactor, CopyingOverAFactorWithMoreKindsLeavesTheRestEmpty) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Ones(4, 2);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(4, 1.0, 4.0);
  const std::vector<int> few{0, 1, 0, 1}, many{0, 5, 9, 9};
  RowFactor small(2), large(2);
  small.add_rows(A, b, few);
  large.add_rows(A, b, many);
  EXPECT_GT(large.kind(9).count, 0.0);
  large = small;
  for (int k = 0; k < window::kMaxRowKinds; ++k) {
    EXPECT_EQ(large.kind(k).count, small.kind(k).count) << k;
    EXPECT_EQ(large.kind(k).m2, small.kind(k).m2) << k;
  }
  EXPECT_EQ(large.centred_total_sum_of_squares(), small.centred_total_sum_of_squares());
  const RowFactor copied(large);
  EXPECT_EQ(copied.kind(1).mean, small.kind(1).mean);
  EXPECT_EQ(copied.kind(5).count, 0.0);
  EXPECT_EQ(Eigen::MatrixXd(copied.triangle()), Eigen::MatrixXd(small.triangle()));
}

TEST(RowFactor, RefusesSizesItCannotHold) {
  EXPECT_THROW(RowFactor(window::kMaxUnknowns + 1), std::invalid_argument);
  RowFactor f(2);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Ones(2, 3);
  EXPECT_THROW(f.add_rows(A, Eigen::VectorXd::Ones(2), {}), std::invalid_argument);
  const std::vector<int> bad{0, window::kMaxRowKinds};
  EXPECT_THROW(f.add_rows(Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(2), bad),
               std::invalid_argument);
  EXPECT_THROW(SlidingWindowQR(2, 0), std::invalid_argument);
}

// Every window length, the small ones included: the blocks are of
// max(1, window / 2) samples, and which factors make the window changes with
// the length's parity and as it fills.
TEST(SlidingWindowQR, HoldsExactlyTheLastWindowSamples) {
  for (const std::size_t W : {1u, 2u, 3u, 4u, 5u, 7u, 30u}) {
    // Samples with 0 to 3 rows each, so that row counts and sample counts differ.
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n01;
    const Eigen::Index k = 2;
    const std::size_t n = 4 * W + 40;
    std::vector<Eigen::MatrixXd> As;
    std::vector<Eigen::VectorXd> bs;
    std::vector<std::vector<int>> ks;
    SlidingWindowQR queue(k, W);
    EXPECT_EQ(queue.current().rows(), 0u);
    for (std::size_t s = 0; s < n; ++s) {
      const Eigen::Index m = static_cast<Eigen::Index>(s % 4);
      As.push_back(Eigen::MatrixXd::NullaryExpr(m, k, [&] { return n01(rng); }));
      bs.push_back(Eigen::VectorXd::NullaryExpr(m, [&] { return n01(rng); }));
      ks.push_back(std::vector<int>(static_cast<std::size_t>(m), static_cast<int>(s % 2)));
      queue.push(As.back(), bs.back(), ks.back());
      RowFactor scratch(k);
      const std::size_t first = s + 1 >= W ? s + 1 - W : 0;
      for (std::size_t t = first; t <= s; ++t) scratch.add_rows(As[t], bs[t], ks[t]);
      const RowFactor& held = queue.current();
      EXPECT_EQ(queue.samples(), s - first + 1);
      ASSERT_EQ(held.rows(), scratch.rows()) << "window " << W << ", sample " << s;
      const Eigen::MatrixXd Th = held.triangle(), Ts = scratch.triangle();
      EXPECT_LT((Th.transpose() * Th - Ts.transpose() * Ts).norm(),
                1e-12 * (1.0 + Ts.squaredNorm()))
          << "window " << W << ", sample " << s;
      EXPECT_NEAR(held.centred_total_sum_of_squares(), scratch.centred_total_sum_of_squares(),
                  1e-12 * (1.0 + scratch.centred_total_sum_of_squares()))
          << "window " << W << ", sample " << s;
    }
  }
}

// The worst case, not the average, is bounded: no push rotates more than its
// own rows twice and one older sample's once, at any window length. (The
// two-stack queue it replaced rebuilt all `window` samples' suffix factors in
// one push: 30 samples' rows at window 30.)
TEST(SlidingWindowQR, NoPushDoesMoreThanAConstantAmountOfWork) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  for (const std::size_t W : {1u, 2u, 9u, 30u, 200u}) {
    SlidingWindowQR queue(3, W);
    std::size_t worst = 0;
    for (std::size_t s = 0; s < 5 * W + 10; ++s) {
      const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(2, 3, [&] { return n01(rng); });
      const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(2, [&] { return n01(rng); });
      const std::vector<int> kinds{0, 1};
      queue.push(A, b, kinds);
      worst = std::max(worst, queue.rows_rotated_by_last_push());
    }
    // Two rows into the prefix and `ext`, and one older sample's two into a suffix.
    EXPECT_EQ(worst, 6u) << "window " << W;
  }
}

// Worst relative disagreements over the compared windows. Where the window
// is ill-conditioned no double-precision method determines the estimate to
// 1e-9: the from-scratch fit itself is then as far from an extended-precision
// solution as from the incremental one (c1 windows reach condition numbers of
// a few 1e6; the estimate's sensitivity to rounding grows as eps cond^2, the
// SSR's as eps cond). So: the estimate and R^2 to 1e-9 relative in every
// window with condition <= kWellConditioned (the paper's acceptance limit is
// 1e4); in every window, chi^2, the condition number and the unexplained
// share 1 - R^2 to 1e-9, and the estimate within the double-precision bound
// 1e-9 + 0.1 eps cond^2 (measured: at most 0.013 eps cond^2).
// R^2 = 1 - SSR/SST is itself ill-conditioned where a window explains almost
// nothing: a relative rounding d of SSR/SST moves it by (1 - R^2) d, relative
// (1 - R^2) / R^2 d (c3 windows have R^2 ~1e-3, where 1e-12 in SSR, the
// from-scratch fit's own rounding, is 1e-9 in R^2). So R^2's relative
// difference is divided by that sensitivity where it exceeds 1 (R^2 < 1/2);
// the raw worst is printed.
constexpr double kWellConditioned = 1e5;

struct Disagreement {
  double x = 0.0, r2 = 0.0, r2_raw = 0.0;  // well-conditioned windows
  double chi2 = 0.0, condition = 0.0, unexplained = 0.0, x_over_bound = 0.0;  // every window
  double x_ill = 0.0, r2_ill = 0.0;  // the others, for the record
  std::size_t compared = 0, well_conditioned = 0, rank_mismatches = 0;
};

// Slides over `samples` samples of the cyclic stream and compares every
// `stride`-th window with the from-scratch fit of its rows.
Disagreement compare_over_stream(const test::CyclicRows& stream, std::size_t samples, std::size_t W,
                                 std::size_t stride) {
  Disagreement d;
  const Eigen::Index k = stream.rows().A.cols();
  SlidingWindowQR queue(k, W);
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  std::vector<int> kinds;
  for (std::size_t s = 0; s < samples; ++s) {
    queue.push(stream.A(s), stream.b(s), stream.kinds(s));
    if (s + 1 < W) continue;
    const std::size_t start = s + 1 - W;
    // The windows near the end show what a long stream did to the factors.
    if (start % stride != 0 && s + 2000 < samples) continue;
    const RowFactor& factor = queue.current();
    const window::WindowFit fit = window::fit_window(factor);
    stream.gather(start, W, A, b, kinds);
    const test::ScratchFit ref = test::scratch_fit(A, b);
    ++d.compared;
    if (fit.rank != ref.rank) ++d.rank_mismatches;
    // Estimates compared in the column-scaled coordinates the fit works in,
    // where every unknown counts alike whatever its unit.
    const Eigen::VectorXd scale = A.colwise().norm().transpose();
    const Eigen::VectorXd xs = fit.x.cwiseProduct(scale), rs = ref.x.cwiseProduct(scale);
    const double dx = (xs - rs).norm() / rs.norm();
    const double r2 = window::centred_r2(factor, fit.x);
    const double r2_ref = test::scratch_centred_r2(b, b - A * ref.x, kinds);
    const double dr2 = relative(r2, r2_ref);
    const double eps = std::numeric_limits<double>::epsilon();
    d.x_over_bound =
        std::max(d.x_over_bound, dx / (kTolerance + 0.1 * eps * ref.condition * ref.condition));
    d.unexplained = std::max(d.unexplained, relative(1.0 - r2, 1.0 - r2_ref));
    d.chi2 = std::max(d.chi2, relative(fit.chi2, ref.chi2));
    d.condition = std::max(d.condition, relative(fit.condition, ref.condition));
    if (ref.condition <= kWellConditioned) {
      ++d.well_conditioned;
      d.x = std::max(d.x, dx);
      d.r2 = std::max(d.r2, dr2 / std::max(1.0, (1.0 - r2_ref) / std::abs(r2_ref)));
      d.r2_raw = std::max(d.r2_raw, dr2);
    } else {
      d.x_ill = std::max(d.x_ill, dx);
      d.r2_ill = std::max(d.r2_ill, dr2);
    }
  }
  return d;
}

struct StreamCase {
  const char* name;
  StateModel (*state)();
};

// ctest names a value-parameterised test after its printed value: the state,
// not the struct's bytes (which hold addresses and change from run to run).
void PrintTo(const StreamCase& c, std::ostream* out) { *out << c.name; }

class LongStream : public ::testing::TestWithParam<StreamCase> {};

TEST_P(LongStream, EqualsTheFromScratchFitTo1e9Relative) {
  static const std::vector<PoseMatrix> poses = test::joined_logs(4, 2);
  const test::CyclicRows stream(state_rows(GetParam().state(), poses));
  ASSERT_GT(stream.period(), 3000u);
  const Disagreement d = compare_over_stream(stream, kStreamSamples, 30, 97);
  EXPECT_GT(d.compared, kStreamSamples / 100);
  EXPECT_GT(d.well_conditioned, d.compared / 2);
  EXPECT_EQ(d.rank_mismatches, 0u);
  EXPECT_LT(d.x, kTolerance);
  EXPECT_LT(d.r2, kTolerance);
  EXPECT_LT(d.chi2, kTolerance);
  EXPECT_LT(d.condition, kTolerance);
  EXPECT_LT(d.unexplained, kTolerance);
  EXPECT_LT(d.x_over_bound, 1.0);
  std::cout << GetParam().name << ": " << d.compared << " windows compared over " << kStreamSamples
            << " samples, " << d.well_conditioned << " with condition <= 1e5; worst relative x "
            << d.x << ", R^2 " << d.r2 << " over its sensitivity (" << d.r2_raw << " raw), chi2 "
            << d.chi2 << ", condition " << d.condition << ", 1 - R^2 " << d.unexplained
            << "; condition > 1e5: x " << d.x_ill << ", R^2 " << d.r2_ill << "\n";
}

INSTANTIATE_TEST_SUITE_P(PegInHole, LongStream,
                         ::testing::Values(StreamCase{"c1", test::c1_tangent},
                                           StreamCase{"c2", test::c2_tangent},
                                           StreamCase{"c3", test::c3_tangent},
                                           StreamCase{"c23", test::c23_tangent}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(MovingWindowFits, EveryWindowOfARunWithPriorRowsMatchesTheScratchFit) {
  // As likelihood_scores with fixed values: the fixed values' deviations are
  // extra unknowns tied to 0 by prior rows appended to every window.
  const auto poses = test::simulated_log(9, 1);
  const StateRows rows = state_rows(test::c23_tangent(), poses);
  const Eigen::Index k = rows.A.cols(), np = 2;
  Eigen::MatrixXd A(rows.A.rows(), k + np);
  A << rows.A, rows.A.leftCols(np);
  Eigen::MatrixXd prior = Eigen::MatrixXd::Zero(np, k + np + 1);
  prior.block(0, k, np, np) << 1.0 / 2e-4, 0.0, 0.3 / 2e-4, 1.0 / 3e-4;
  const std::size_t W = 30;
  const auto fits = window::moving_window_fits(A, rows.b, rows.offset, W, &prior);
  ASSERT_EQ(fits.size(), rows.samples() - W + 1);
  std::vector<Eigen::VectorXd> xs;
  double worst_x = 0.0, worst_chi2 = 0.0, worst_condition = 0.0;
  for (std::size_t j = 0; j < fits.size(); ++j) {
    const Eigen::Index r0 = rows.offset[j], m = rows.offset[j + W] - r0;
    Eigen::MatrixXd Ab(m + np, k + np);
    Ab << A.middleRows(r0, m), prior.leftCols(k + np);
    Eigen::VectorXd bb(m + np);
    bb << rows.b.segment(r0, m), prior.col(k + np);
    const test::ScratchFit ref = test::scratch_fit(Ab, bb);
    ASSERT_EQ(fits[j].rank, ref.rank) << j;
    const Eigen::VectorXd scale = Ab.colwise().norm().transpose();
    worst_x = std::max(worst_x, (Eigen::VectorXd(fits[j].x) - ref.x).cwiseProduct(scale).norm() /
                                    ref.x.cwiseProduct(scale).norm());
    worst_chi2 = std::max(worst_chi2, relative(fits[j].chi2, ref.chi2));
    worst_condition = std::max(worst_condition, relative(fits[j].condition, ref.condition));
    xs.push_back(fits[j].x);
  }
  EXPECT_LT(worst_x, kTolerance);
  EXPECT_LT(worst_chi2, kTolerance);
  EXPECT_LT(worst_condition, kTolerance);
  // R^2 of those estimates on the rows without the prior, as the diagnostics report it.
  const auto r2 = window::moving_window_r2(A, rows.b, rows.row_kind, rows.offset, W, xs);
  ASSERT_EQ(r2.size(), fits.size());
  for (std::size_t j = 0; j < r2.size(); ++j) {
    const Eigen::Index r0 = rows.offset[j], m = rows.offset[j + W] - r0;
    const Eigen::VectorXd b = rows.b.segment(r0, m);
    const double ref = test::scratch_centred_r2(
        b, b - A.middleRows(r0, m) * xs[j],
        std::span<const int>(rows.row_kind)
            .subspan(static_cast<std::size_t>(r0), static_cast<std::size_t>(m)));
    EXPECT_LT(relative(r2[j], ref), kTolerance) << j;
  }
}

TEST(FitRows, IsTheOracleFitOnEveryWindowOfTheNetwork) {
  // The core's from-scratch fit (one-sided Jacobi for the condition number)
  // against the oracle (Eigen's SVD) on every window of each state's rows,
  // c1's conditioned up to ~1e7 among them.
  const auto poses = test::simulated_log(9, 1);
  const std::size_t W = 30;
  std::size_t compared = 0;
  for (const auto make :
       {test::c1_tangent, test::c2_tangent, test::c3_tangent, test::c23_tangent}) {
    const StateRows rows = state_rows(make(), poses);
    for (std::size_t j = 0; j + W <= rows.samples(); ++j) {
      const Eigen::Index r0 = rows.offset[j], m = rows.offset[j + W] - r0;
      const auto A = rows.A.middleRows(r0, m);
      const auto b = rows.b.segment(r0, m);
      const window::RowsFit fit = window::fit_rows(A, b);
      const test::ScratchFit ref = test::scratch_fit(A, b);
      ASSERT_EQ(fit.rank, ref.rank) << j;
      // The same pivoted QR: the same estimate; only the SVDs differ.
      ASSERT_TRUE(fit.x == ref.x) << j;
      EXPECT_LT(relative(fit.chi2, ref.chi2), kTolerance) << j;
      EXPECT_LT(relative(fit.condition, ref.condition), kTolerance) << j;
      const window::RowsFit quick = window::fit_rows(A, b, false);
      EXPECT_TRUE(quick.x == fit.x && quick.chi2 == fit.chi2 && std::isnan(quick.condition)) << j;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000u);
  const window::RowsFit empty = window::fit_rows(Eigen::MatrixXd(0, 3), Eigen::VectorXd(0));
  EXPECT_TRUE(empty.x == Eigen::VectorXd::Zero(3));
  EXPECT_EQ(empty.rank, 0);
  EXPECT_TRUE(std::isinf(empty.condition));
}

// The segmentation fits b - A_f g for many values g of the unknowns it holds
// fixed from one factorisation (ReferenceFits): each column of
// basic_solutions must be fit_rows' estimate for that right side, and their
// combination the estimate for b - A_f g. Each state's rows of every window,
// with its globals fixed (the segmentation's case) and with only the first
// column fixed (c1's windows then reach condition numbers near 1e7).
TEST(BasicSolutions, TheirCombinationIsTheFitOfTheCombinedRightSide) {
  const auto poses = test::simulated_log(9, 1);
  const std::size_t W = 30;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> unit;
  double worst_column = 0.0, worst_combined = 0.0;
  std::size_t compared = 0;
  for (const auto make :
       {test::c1_tangent, test::c2_tangent, test::c3_tangent, test::c23_tangent}) {
    const StateModel state = make();
    const StateRows rows = state_rows(state, poses);
    const auto globals = static_cast<Eigen::Index>(state.global_parameters().size());
    for (const Eigen::Index nf : {globals, Eigen::Index{1}}) {
      const Eigen::Index k = rows.A.cols() - nf;
      for (std::size_t j = 0; j + W <= rows.samples(); j += 7) {
        const Eigen::Index r0 = rows.offset[j], m = rows.offset[j + W] - r0;
        const Eigen::MatrixXd A_free = rows.A.block(r0, nf, m, k);
        const Eigen::MatrixXd A_fixed = rows.A.block(r0, 0, m, nf);
        const Eigen::VectorXd b = rows.b.segment(r0, m);
        Eigen::MatrixXd B(m, 1 + nf);
        B << b, A_fixed;
        const Eigen::MatrixXd X = window::basic_solutions(A_free, B);
        ASSERT_EQ(X.rows(), k);
        ASSERT_EQ(X.cols(), 1 + nf);
        for (Eigen::Index c = 0; c <= nf; ++c) {
          const Eigen::VectorXd x = window::fit_rows(A_free, B.col(c), false).x;
          worst_column = std::max(worst_column, (X.col(c) - x).norm() / x.norm());
        }
        Eigen::VectorXd g(nf);
        for (Eigen::Index a = 0; a < nf; ++a) g(a) = 0.01 * unit(rng);
        const Eigen::VectorXd x = window::fit_rows(A_free, b - A_fixed * g, false).x;
        const Eigen::VectorXd combined = X.col(0) - X.rightCols(nf) * g;
        worst_combined = std::max(worst_combined, (combined - x).norm() / x.norm());
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 200u);
  EXPECT_LT(worst_column, 1e-9);
  EXPECT_LT(worst_combined, 1e-9);
  std::cout << "worst relative difference: per column " << worst_column << ", combined "
            << worst_combined << "\n";

  // A rank-deficient A (a column twice): the same basic solution, the
  // direction below the pivot threshold left at zero.
  Eigen::MatrixXd A(6, 3);
  A << 1, 2, 1, 0, 1, 0, 2, 0, 2, 1, 1, 1, 3, 1, 3, 0, 2, 0;
  Eigen::MatrixXd B(6, 2);
  B << 1, 0, 2, 1, 0, 1, 1, 1, 2, 0, 1, 3;
  const Eigen::MatrixXd X = window::basic_solutions(A, B);
  for (Eigen::Index c = 0; c < 2; ++c)
    EXPECT_LT((X.col(c) - window::fit_rows(A, B.col(c)).x).norm(), 1e-12) << c;
  EXPECT_EQ(window::fit_rows(A, B.col(0)).rank, 2);
  // No rows, no columns: zeros of the shape asked for; rows that differ: an error.
  EXPECT_TRUE(window::basic_solutions(Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 2)) ==
              Eigen::MatrixXd::Zero(3, 2));
  EXPECT_EQ(window::basic_solutions(Eigen::MatrixXd(4, 0), Eigen::MatrixXd::Ones(4, 2)).size(), 0);
  EXPECT_THROW(window::basic_solutions(Eigen::MatrixXd::Ones(4, 2), Eigen::MatrixXd::Ones(3, 1)),
               std::invalid_argument);
}

TEST(SlideWindows, ChosenStartsGetTheFactorsOfTheFullSlideAndNothingElse) {
  const auto poses = test::simulated_log(9, 1);
  const StateRows rows = state_rows(test::c2_tangent(), poses);
  const std::size_t W = 30, n = rows.samples();
  std::vector<Eigen::MatrixXd> every;
  window::slide_windows(rows.A, rows.b, rows.row_kind, rows.offset, W, std::nullopt,
                        [&](std::size_t start, const RowFactor& factor) {
                          ASSERT_EQ(start, every.size());
                          every.push_back(factor.triangle());
                        });
  ASSERT_EQ(every.size(), n - W + 1);
  const std::vector<std::size_t> starts = {0, 7, 8, 50, n - W};
  std::vector<std::size_t> seen;
  window::slide_windows(rows.A, rows.b, rows.row_kind, rows.offset, W, starts,
                        [&](std::size_t start, const RowFactor& factor) {
                          // The same pushes in the same order: the same bits.
                          EXPECT_TRUE(factor.triangle() == every[start]) << start;
                          seen.push_back(start);
                        });
  EXPECT_EQ(seen, starts);
  std::size_t visits = 0;
  auto count = [&](std::size_t, const RowFactor&) { ++visits; };
  window::slide_windows(rows.A, rows.b, rows.row_kind, rows.offset, W,
                        std::span<const std::size_t>(), count);
  window::slide_windows(rows.A, rows.b, {}, rows.offset, n + 1, std::span<const std::size_t>(),
                        count);  // nothing asked: no window needed
  EXPECT_EQ(visits, 0u);
  for (const std::vector<std::size_t>& bad :
       {std::vector<std::size_t>{n - W + 1}, {5, 5}, {9, 4}}) {
    EXPECT_THROW(window::slide_windows(rows.A, rows.b, {}, rows.offset, W, bad, count),
                 std::invalid_argument);
  }
  EXPECT_THROW(window::slide_windows(rows.A, rows.b, {}, rows.offset, n + 1, std::nullopt, count),
               std::invalid_argument);
  EXPECT_EQ(visits, 0u);
}

}  // namespace
}  // namespace contactid
