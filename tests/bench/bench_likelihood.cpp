// The segmentation's scoring as it is now (likelihood_scores, every window
// solved from scratch, plus the per-sample residual covariance), on the
// peg-in-hole network's contact states: with every unknown fitted (the
// loop's first pass) and with the global parameters fixed at their true
// values (the later passes). Items are samples of the whole network.
#include <benchmark/benchmark.h>

#include "contactid/segment/state_scores.hpp"
#include "peak_memory.hpp"
#include "peg_row_stream.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

struct Network {
  std::vector<PoseMatrix> poses;
  std::vector<StateModel> states;
  FixedValues globals;
};

const Network& network() {
  static const Network n = [] {
    Network out;
    out.poses = test::joined_logs(1, 2);
    out.states = {test::c1_tangent(), test::c2_tangent(), test::c3_tangent(), test::c23_tangent()};
    sim::SimConfig truth;  // simulated_log keeps the default geometry
    out.globals.values = {
        {"peg_radius", truth.peg_radius},         {"peg_length", truth.peg_length},
        {"surface_height", truth.surface_height}, {"hole_center_x", truth.hole_center_x},
        {"hole_center_y", truth.hole_center_y},   {"hole_radius", truth.hole_radius}};
    for (const auto& [name, v] : out.globals.values) out.globals.covariance[name][name] = 1e-8;
    return out;
  }();
  return n;
}

void run_scores(benchmark::State& st, const FixedValues& fixed) {
  const Network& n = network();
  const PoseNoise noise{5e-5, 0.05 * sim::kDeg, 0};
  const ScoreSettings settings;  // window 30
  for (auto _ : st)
    for (const auto& s : n.states) {
      StateScores scores = likelihood_scores(s, n.poses, fixed, noise, settings);
      benchmark::DoNotOptimize(scores.score.data());
    }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(n.poses.size()));
  st.counters["samples"] = static_cast<double>(n.poses.size());
  st.counters["peak_rss_MB"] = bench::peak_rss_megabytes();
}

void BM_LikelihoodScoresAllFitted(benchmark::State& st) { run_scores(st, FixedValues{}); }
BENCHMARK(BM_LikelihoodScoresAllFitted)->Unit(benchmark::kMillisecond);

void BM_LikelihoodScoresGlobalsFixed(benchmark::State& st) { run_scores(st, network().globals); }
BENCHMARK(BM_LikelihoodScoresGlobalsFixed)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace contactid
