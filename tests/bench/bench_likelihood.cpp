// The segmentation's scoring (likelihood_scores: the windows' unweighted
// fits, the per-sample residual covariance and whitening, the whitened fits
// by the moving window), on the peg-in-hole network's contact states: with
// every unknown fitted and with the global parameters fixed at their true
// values (the loop's rounds). In the same process, the same scores with
// every window fitted from its own rows (the reference path,
// ScoreSettings::incremental_windows false: the code before 2026-12-24) and
// without the windows' diagnostics (the loop's start and the tilt search's
// cells). Items are samples of the whole network.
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

void run_scores(benchmark::State& st, const FixedValues& fixed,
                const ScoreSettings& settings = {}) {  // window 30
  const Network& n = network();
  const PoseNoise noise{5e-5, 0.05 * sim::kDeg, 0};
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

void BM_LikelihoodScoresGlobalsFixedFromScratch(benchmark::State& st) {
  ScoreSettings settings;
  settings.incremental_windows = false;
  run_scores(st, network().globals, settings);
}
BENCHMARK(BM_LikelihoodScoresGlobalsFixedFromScratch)->Unit(benchmark::kMillisecond);

void BM_LikelihoodScoresGlobalsFixedScoresOnly(benchmark::State& st) {
  ScoreSettings settings;
  settings.window_diagnostics = false;
  run_scores(st, network().globals, settings);
}
BENCHMARK(BM_LikelihoodScoresGlobalsFixedScoresOnly)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace contactid
