// How the cost per sample grows with the log: the whole pipeline
// (segment_and_estimate) and the estimation alone (estimate_segments on the
// simulator's true segments), each at a short and a long log in the same
// process, so that the two rates are measured alike. Args are the numbers of
// insertions of the short and the long log (~475 samples each, 50 Hz). The
// figure is long_over_short: CPU time per sample of the long log over that of
// the short one, 1.0 when the cost is linear in the log. Items are samples of
// both logs.
#include <benchmark/benchmark.h>
#include <time.h>

#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/estimate/segments.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/segmentation.hpp"
#include "labelled_run.hpp"
#include "peak_memory.hpp"
#include "peg_row_stream.hpp"

namespace contactid {
namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU seconds per sample of `run` on each log, and the counters.
template <typename Run>
void measure_two_lengths(benchmark::State& st, const std::size_t samples[2], Run run) {
  double seconds[2] = {0.0, 0.0};
  // Untimed: the first run pays what is paid once (plugins' lazy binding,
  // the heap's growth, cold caches), which would count against the short log.
  run(0);
  for (auto _ : st)
    for (int k = 0; k < 2; ++k) {
      const double start = cpu_seconds();
      run(k);
      seconds[k] += cpu_seconds() - start;
    }
  const double n = static_cast<double>(st.iterations());
  const double per_sample[2] = {seconds[0] / n / static_cast<double>(samples[0]),
                                seconds[1] / n / static_cast<double>(samples[1])};
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(samples[0] + samples[1]));
  st.counters["short_samples"] = static_cast<double>(samples[0]);
  st.counters["long_samples"] = static_cast<double>(samples[1]);
  st.counters["short_samples_per_s"] = 1.0 / per_sample[0];
  st.counters["long_samples_per_s"] = 1.0 / per_sample[1];
  st.counters["long_over_short"] = per_sample[1] / per_sample[0];
  st.counters["peak_rss_MB"] = bench::peak_rss_megabytes();
}

void BM_PipelineScaling(benchmark::State& st) {
  const TaskConfig task =
      load_task_config(std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml");
  const SegmentationSetup setup =
      segmentation_setup(task, test::task_states(task), estimation_options(task));
  const std::vector<std::vector<PoseMatrix>> logs[2] = {
      {test::simulated_log(1, static_cast<int>(st.range(0)))},
      {test::simulated_log(1, static_cast<int>(st.range(1)))}};
  const std::size_t samples[2] = {logs[0][0].size(), logs[1][0].size()};
  measure_two_lengths(st, samples, [&](int k) {
    SegmentationOutcome out = segment_and_estimate(setup, logs[k]);
    benchmark::DoNotOptimize(out.states.data());
  });
}
BENCHMARK(BM_PipelineScaling)->Args({1, 2})->Args({5, 20})->Iterations(1)->Unit(benchmark::kSecond);

void BM_EstimateScaling(benchmark::State& st) {
  std::vector<Trajectory> logs[2];
  for (int k = 0; k < 2; ++k) {
    sim::SimConfig c;
    c.position_noise = 5e-5;
    c.orientation_noise = 0.05 * sim::kDeg;
    c.seed = 1;
    c.insertions = static_cast<int>(st.range(k));
    logs[k].push_back(sim::simulate(c).trajectory);
  }
  const EstimationOptions options = test::labelled_options();
  (void)test::tangent_states();  // loads the plugins once, outside the timed runs
  const std::size_t samples[2] = {logs[0][0].samples.size(), logs[1][0].samples.size()};
  measure_two_lengths(st, samples, [&](int k) {
    EstimationResult out = test::estimate_labelled(logs[k], options);
    benchmark::DoNotOptimize(out.states.data());
  });
}
BENCHMARK(BM_EstimateScaling)->Args({1, 2})->Args({10, 40})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace contactid
