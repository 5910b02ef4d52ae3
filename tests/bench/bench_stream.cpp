// Streaming latency per sample (issue 5: p99 <= 20 us): the time from a
// pose arriving to its decision and estimates being ready (StreamEngine::push
// and estimates(), what one JSON line of contactid-estimate --stream needs;
// parsing and printing not included), on the peg-in-hole network at window
// 30, fed a noisy simulated insertion over and over. Every push is timed on
// its own: median_us and p99_us are over all of them.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "contactid/estimate/task_options.hpp"
#include "contactid/stream/stream_engine.hpp"
#include "peak_memory.hpp"
#include "peg_row_stream.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

using test::example_task;

void run_stream(benchmark::State& st, bool globals_fixed) {
  const std::vector<PoseMatrix> poses = test::simulated_log(1, 3);
  stream::StreamSetup setup =
      stream::stream_setup(example_task(), test::task_states(example_task()));
  setup.noise = PoseNoise{5e-5, 0.05 * sim::kDeg, 0};
  if (globals_fixed) test::hold_peg_at_truth(setup.fixed);
  stream::StreamEngine engine(std::move(setup));
  std::vector<double> micros;
  micros.reserve(1 << 20);
  std::size_t i = 0;
  const double period = poses[1].t - poses[0].t;
  const double span = poses.back().t - poses.front().t + period;
  for (auto _ : st) {
    PoseMatrix p = poses[i % poses.size()];
    p.t += span * static_cast<double>(i / poses.size());  // the stream goes on in time
    const auto start = std::chrono::steady_clock::now();
    const stream::StreamStep& step = engine.push(p);
    const auto estimates = engine.estimates();
    const auto stop = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(step.state);
    benchmark::DoNotOptimize(estimates.size());
    if (micros.size() < micros.capacity())
      micros.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    ++i;
  }
  std::sort(micros.begin(), micros.end());
  auto quantile = [&](double q) {
    return micros.empty()
               ? 0.0
               : micros[static_cast<std::size_t>(q * static_cast<double>(micros.size() - 1))];
  };
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()));
  st.counters["median_us"] = quantile(0.5);
  st.counters["p99_us"] = quantile(0.99);
  st.counters["max_us"] = quantile(1.0);
  st.counters["samples"] = static_cast<double>(i);
  st.counters["peak_rss_MB"] = bench::peak_rss_megabytes();
}

void BM_StreamLatencyAllFitted(benchmark::State& st) { run_stream(st, false); }
BENCHMARK(BM_StreamLatencyAllFitted)->Unit(benchmark::kMicrosecond);

void BM_StreamLatencyGlobalsFixed(benchmark::State& st) { run_stream(st, true); }
BENCHMARK(BM_StreamLatencyGlobalsFixed)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace contactid
