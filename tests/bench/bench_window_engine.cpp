// Segmentation-engine throughput on the peg-in-hole network at window 30:
// every window of every contact state (c1, c2, c3, c23) fitted as the
// segmentation needs it (estimate, chi^2, rank, column-scaled condition
// number, R^2 centred per row kind), by the incremental moving window and by
// the from-scratch recompute of each window, over the same real rows of
// noisy simulated insertions. Items are samples of the whole network.
#include <benchmark/benchmark.h>

#include "contactid/window/sliding_window.hpp"
#include "contactid/window/window_fit.hpp"
#include "peak_memory.hpp"
#include "peg_row_stream.hpp"
#include "peg_support.hpp"
#include "window_reference.hpp"

namespace contactid {
namespace {

constexpr std::size_t kWindow = 30;

const std::vector<PoseMatrix>& network_poses() {
  static const std::vector<PoseMatrix> poses = test::joined_logs(2, 2);
  return poses;
}

const std::vector<StateModel>& network_states() {
  static const std::vector<StateModel> states{test::c1_tangent(), test::c2_tangent(),
                                              test::c3_tangent(), test::c23_tangent()};
  return states;
}

const std::vector<StateRows>& network_rows() {
  static const std::vector<StateRows> rows = [] {
    std::vector<StateRows> out;
    for (const auto& s : network_states()) out.push_back(state_rows(s, network_poses()));
    return out;
  }();
  return rows;
}

std::span<const int> kinds_of(const StateRows& r, Eigen::Index first, Eigen::Index count) {
  return std::span<const int>(r.row_kind)
      .subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(count));
}

void finish(benchmark::State& st, std::size_t samples) {
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(samples));
  st.counters["samples"] = static_cast<double>(samples);
  st.counters["peak_rss_MB"] = bench::peak_rss_megabytes();
}

// The incremental engine: push each sample's rows, fit the window.
void BM_EngineIncremental(benchmark::State& st) {
  const auto& all = network_rows();
  for (auto _ : st) {
    for (const StateRows& r : all) {
      window::SlidingWindowQR queue(r.A.cols(), kWindow);
      for (std::size_t s = 0; s < r.samples(); ++s) {
        const Eigen::Index r0 = r.offset[s], m = r.rows_of(s);
        queue.push(r.A.middleRows(r0, m), r.b.segment(r0, m), kinds_of(r, r0, m));
        if (!queue.full()) continue;
        const window::RowFactor& factor = queue.current();
        const window::WindowFit fit = window::fit_window(factor);
        const double r2 = window::centred_r2(factor, fit.x);
        benchmark::DoNotOptimize(fit);
        benchmark::DoNotOptimize(r2);
      }
    }
  }
  finish(st, network_poses().size());
}
BENCHMARK(BM_EngineIncremental)->Unit(benchmark::kMillisecond);

// Only the window's factor kept up to date (no fit): the O(1) part.
void BM_EngineFactorUpdateOnly(benchmark::State& st) {
  const auto& all = network_rows();
  for (auto _ : st) {
    for (const StateRows& r : all) {
      window::SlidingWindowQR queue(r.A.cols(), kWindow);
      for (std::size_t s = 0; s < r.samples(); ++s) {
        const Eigen::Index r0 = r.offset[s], m = r.rows_of(s);
        queue.push(r.A.middleRows(r0, m), r.b.segment(r0, m), kinds_of(r, r0, m));
        if (queue.full()) benchmark::DoNotOptimize(queue.current().triangle().data());
      }
    }
  }
  finish(st, network_poses().size());
}
BENCHMARK(BM_EngineFactorUpdateOnly)->Unit(benchmark::kMillisecond);

// The baseline: every window solved from its own rows by the core's
// from-scratch fit (window::fit_rows, the segmentation's path when the moving
// window is off, with the same condition-number SVD as the engine), and R^2
// from the residual, as that path computes it.
void BM_EngineFromScratch(benchmark::State& st) {
  const auto& all = network_rows();
  for (auto _ : st) {
    for (const StateRows& r : all) {
      for (std::size_t j = 0; j + kWindow <= r.samples(); ++j) {
        const Eigen::Index r0 = r.offset[j], m = r.offset[j + kWindow] - r0;
        const auto A = r.A.middleRows(r0, m);
        const auto b = r.b.segment(r0, m);
        const window::RowsFit fit = window::fit_rows(A, b);
        const double r2 = test::scratch_centred_r2(b, b - A * fit.x, kinds_of(r, r0, m));
        benchmark::DoNotOptimize(fit);
        benchmark::DoNotOptimize(r2);
      }
    }
  }
  finish(st, network_poses().size());
}
BENCHMARK(BM_EngineFromScratch)->Unit(benchmark::kMillisecond);

// Building the network's rows from the poses (the plugins' work), which any
// engine needs before it can fit.
void BM_NetworkRowsFromPoses(benchmark::State& st) {
  for (auto _ : st)
    for (const auto& s : network_states()) {
      StateRows r = state_rows(s, network_poses());
      benchmark::DoNotOptimize(r.A.data());
    }
  finish(st, network_poses().size());
}
BENCHMARK(BM_NetworkRowsFromPoses)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace contactid
