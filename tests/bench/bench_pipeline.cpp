// The whole current pipeline (segment_and_estimate: scoring, decoding and
// estimation in the loop, with the example task's settings) on noisy
// simulated 50 Hz logs of increasing length: Arg is the number of
// insertions, ~475 samples each. Items are samples.
#include <benchmark/benchmark.h>

#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/segmentation.hpp"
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

}  // namespace
}  // namespace contactid
