// The whole current pipeline (segment_and_estimate: scoring, decoding and
// estimation in the loop, with the example task's settings) on noisy
// simulated 50 Hz logs of increasing length: Arg is the number of
// insertions, ~475 samples each. Items are samples.
#include <benchmark/benchmark.h>

#include <chrono>

#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/segmentation.hpp"
#include "contactid/task/sample_durations.hpp"
#include "peak_memory.hpp"
#include "peg_row_stream.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

SegmentationSetup example_setup() {
  const TaskConfig task =
      load_task_config(std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml");
  return segmentation_setup(task, test::task_states(task), estimation_options(task));
}

void BM_Pipeline(benchmark::State& st) {
  const SegmentationSetup setup = example_setup();
  const std::vector<std::vector<PoseMatrix>> poses{
      test::simulated_log(1, static_cast<int>(st.range(0)))};
  std::size_t iterations_of_loop = 0;
  for (auto _ : st) {
    SegmentationOutcome out = segment_and_estimate(setup, poses);
    iterations_of_loop = out.iterations.size();
    benchmark::DoNotOptimize(out.states.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(poses[0].size()));
  st.counters["samples"] = static_cast<double>(poses[0].size());
  st.counters["loop_iterations"] = static_cast<double>(iterations_of_loop);
  st.counters["peak_rss_MB"] = bench::peak_rss_megabytes();
}
BENCHMARK(BM_Pipeline)->Arg(2)->Arg(10)->Arg(40)->Iterations(1)->Unit(benchmark::kSecond);

// The same pipeline with 1 and with 2 threads (EstimationOptions::threads)
// on one log, each run timed by the wall clock, in the same process: the
// ratio is the parallel speed-up. Arg is the rate (Hz) of a log of one
// insertion, with the example task's durations given in seconds (0.6 s
// window, 0.2 s minimum segment, switch penalty set for 50 Hz). The two runs'
// labels and estimates must be identical, or the benchmark fails.
void BM_PipelineThreads(benchmark::State& st) {
  TaskConfig task =
      load_task_config(std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml");
  const double rate = static_cast<double>(st.range(0));
  task.segmentation.window_seconds = 0.6;
  task.segmentation.min_segment_seconds = 0.2;
  task.segmentation.switch_penalty_rate = 50.0;
  task.segmentation = at_sample_period(task.segmentation, 1.0 / rate);
  SegmentationSetup setup =
      segmentation_setup(task, test::task_states(task), estimation_options(task));
  const std::vector<std::vector<PoseMatrix>> poses{test::simulated_log(1, 1, rate)};
  double seconds[2] = {0.0, 0.0};
  // Untimed, with both threads: the first run pays what is paid once
  // (plugins' lazy binding, the heap's growth and its second arena, cold
  // caches), which would count against the one-thread run timed first.
  setup.estimation.threads = 2;
  benchmark::DoNotOptimize(segment_and_estimate(setup, poses).states.data());
  for (auto _ : st) {
    SegmentationOutcome out[2];
    for (unsigned threads : {1u, 2u}) {
      setup.estimation.threads = threads;
      const auto start = std::chrono::steady_clock::now();
      out[threads - 1] = segment_and_estimate(setup, poses);
      seconds[threads - 1] =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    bool same = out[0].states == out[1].states &&
                out[0].estimate.parameters.size() == out[1].estimate.parameters.size();
    for (const auto& [name, p] : out[0].estimate.parameters) {
      const auto it = out[1].estimate.parameters.find(name);
      same = same && it != out[1].estimate.parameters.end() && it->second.value == p.value &&
             it->second.std == p.std;
    }
    if (!same) st.SkipWithError("the two-thread run differs from the one-thread run");
    st.SetIterationTime(seconds[0] + seconds[1]);
  }
  st.counters["samples"] = static_cast<double>(poses[0].size());
  st.counters["one_thread_s"] = seconds[0];
  st.counters["two_threads_s"] = seconds[1];
  st.counters["speedup"] = seconds[0] / seconds[1];
  st.counters["peak_rss_MB"] = bench::peak_rss_megabytes();
}
BENCHMARK(BM_PipelineThreads)
    ->Arg(50)
    ->Arg(1000)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace contactid
