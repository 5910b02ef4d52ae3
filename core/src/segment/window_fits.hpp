// The per-window least-squares fits of likelihood_scores (state_scores.cpp),
// in two ways with the same definitions (window_fit.hpp): from each
// window's own rows (a column-scaled pivoted QR of its W samples' rows, the
// reference) and by a moving window over the run (window::SlidingWindowQR:
// each sample's rows reflected into a factor once, and each fitted window
// solved from a (k+1)-square triangle). The segmentation loop scores every
// state of every proposal and round, and from scratch those QRs of
// W x rows-per-sample rows were about a third of a run's time (perf of a
// both-tilt search, 2026-12-24); the moving window is the default, the
// from-scratch path the oracle its tests compare with, and the fallback for
// states larger than a bounded factor holds.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "contactid/window/window_fit.hpp"

namespace contactid::scoring {

/// The windows' rows: sample i's are rows [offset[i], offset[i + 1]) of A and
/// b; `prior` rows (b = 0, A's columns), when not empty, belong to every
/// window.
struct WindowRows {
  Eigen::Ref<const Eigen::MatrixXd> A;
  Eigen::Ref<const Eigen::VectorXd> b;
  std::span<const Eigen::Index> offset;
  const Eigen::MatrixXd& prior;
};

/// Fits of the windows of W samples that start at `starts` (ascending, each
/// at most samples - W); `incremental` picks the moving window where a
/// bounded factor holds the columns.
std::vector<window::RowsFit> fit_windows(const WindowRows& rows,
                                         std::span<const std::size_t> starts, std::size_t W,
                                         bool with_condition, bool incremental);

/// R^2 of window starts[j] at x[j] (NaN where x[j] is empty or SST is 0),
/// centred per row kind: the rows without their prior.
std::vector<double> window_r2(const WindowRows& rows, std::span<const int> row_kind,
                              std::span<const std::size_t> starts, std::size_t W,
                              std::span<const Eigen::VectorXd> x, bool incremental);

}  // namespace contactid::scoring
