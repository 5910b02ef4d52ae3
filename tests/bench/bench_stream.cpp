// Streaming latency per sample (issue 5: p99 <= 20 us): the time from a
// pose arriving to its decision and estimates being ready (StreamEngine::push
// and estimates(), what one JSON line of contactid-estimate --stream needs;
// parsing and printing not included), on the peg-in-hole network at window
// 30, fed a noisy simulated insertion over and over. Every push is timed on
// its own: median_us and p99_us are over all of them.
//
// BM_TimingFloor is the baseline for the tail: a fixed computation of about
// one sample's median length, the same every call, timed the same way. What
// its p99 exceeds its median by belongs to the machine (timer interrupts,
// the hypervisor), not to any code; the stream's excess is read against it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "contactid/estimate/task_options.hpp"
#include "contactid/stream/stream_engine.hpp"
#include "peak_memory.hpp"
#include "peg_row_stream.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

using test::example_task;

// Every timed call's duration; the median, p99 and max of them as counters.
class Latencies {
 public:
  Latencies() { micros_.reserve(1 << 20); }

  template <class Call>
  void time(Call&& call) {
    const auto start = std::chrono::steady_clock::now();
    call();
    const auto stop = std::chrono::steady_clock::now();
    if (micros_.size() < micros_.capacity())
      micros_.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
  }

  void report(benchmark::State& st) {
    std::sort(micros_.begin(), micros_.end());
    auto quantile = [&](double q) {
      return micros_.empty()
                 ? 0.0
                 : micros_[static_cast<std::size_t>(q * static_cast<double>(micros_.size() - 1))];
    };
    st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()));
    st.counters["median_us"] = quantile(0.5);
    st.counters["p99_us"] = quantile(0.99);
    st.counters["max_us"] = quantile(1.0);
    st.counters["samples"] = static_cast<double>(st.iterations());
  }

 private:
  std::vector<double> micros_;
};

void run_stream(benchmark::State& st, bool globals_fixed) {
  const std::vector<PoseMatrix> poses = test::simulated_log(1, 3);
  stream::StreamSetup setup =
      stream::stream_setup(example_task(), test::task_states(example_task()));
  setup.noise = PoseNoise{5e-5, 0.05 * sim::kDeg, 0};
  if (globals_fixed) test::hold_peg_at_truth(setup.fixed);
  stream::StreamEngine engine(std::move(setup));
  Latencies latencies;
  std::size_t i = 0;
  const double period = poses[1].t - poses[0].t;
  const double span = poses.back().t - poses.front().t + period;
  for (auto _ : st) {
    PoseMatrix p = poses[i % poses.size()];
    p.t += span * static_cast<double>(i / poses.size());  // the stream goes on in time
    latencies.time([&] {
      const stream::StreamStep& step = engine.push(p);
      const auto estimates = engine.estimates();
      benchmark::DoNotOptimize(step.state);
      benchmark::DoNotOptimize(estimates.size());
    });
    ++i;
  }
  latencies.report(st);
  st.counters["peak_rss_MB"] = bench::peak_rss_megabytes();
}

void BM_StreamLatencyAllFitted(benchmark::State& st) { run_stream(st, false); }
BENCHMARK(BM_StreamLatencyAllFitted)->Unit(benchmark::kMicrosecond);

void BM_StreamLatencyGlobalsFixed(benchmark::State& st) { run_stream(st, true); }
BENCHMARK(BM_StreamLatencyGlobalsFixed)->Unit(benchmark::kMicrosecond);

// A dependent chain of square roots: no memory traffic, no branches that
// depend on data, the same instructions every call. The argument is the
// chain's length: 1870 takes about the stream's median on this machine
// (2450 did before the moving windows' block reflections, 2026-12-24).
void BM_TimingFloor(benchmark::State& st) {
  const auto steps = static_cast<int>(st.range(0));
  Latencies latencies;
  double x = 1.0;
  for (auto _ : st) {
    latencies.time([&] {
      for (int k = 0; k < steps; ++k) x = std::sqrt(x + 1e-9 * k) * 1.0000001;
      benchmark::DoNotOptimize(x);
    });
  }
  latencies.report(st);
}
BENCHMARK(BM_TimingFloor)->Arg(1870)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace contactid
