// The joint refinement against the two-pass estimate it starts from, on the
// same noisy simulated log segmented by its true labels: Arg is the number
// of insertions (~400 contact samples each). Compare BM_Refine with
// BM_TwoPass at the same Arg for the refinement's cost relative to the
// estimate every run already pays for. Items are samples.
#include <benchmark/benchmark.h>

#include "contactid/refine/refinement.hpp"
#include "labelled_run.hpp"

namespace contactid {
namespace {

struct RefineInput {
  sim::SimResult sim;
  std::vector<std::vector<PoseMatrix>> poses;
  EstimationResult two_pass;
};

RefineInput refine_input(int insertions) {
  sim::SimConfig c;
  c.insertions = insertions;
  c.position_noise = 0.05e-3;
  c.orientation_noise = 0.05 * sim::kDeg;
  RefineInput in{sim::simulate(c), {}, {}};
  in.poses.push_back(to_matrices(in.sim.trajectory));
  in.two_pass = test::estimate_labelled({in.sim.trajectory}, test::labelled_options());
  return in;
}

void BM_TwoPass(benchmark::State& st) {
  const RefineInput in = refine_input(static_cast<int>(st.range(0)));
  for (auto _ : st) {
    EstimationResult r = test::estimate_labelled({in.sim.trajectory}, test::labelled_options());
    benchmark::DoNotOptimize(r.parameters.size());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(in.poses[0].size()));
}
BENCHMARK(BM_TwoPass)->Arg(3)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_Refine(benchmark::State& st) {
  const RefineInput in = refine_input(static_cast<int>(st.range(0)));
  RefinementOptions o;
  o.circle_center_x = "hole_center_x";
  o.circle_center_y = "hole_center_y";
  o.circle_radius = "hole_radius";
  const PoseNoise noise{in.sim.config.position_noise, in.sim.config.orientation_noise, 0};
  int iterations = 0;
  for (auto _ : st) {
    const RefinementResult r = refine(test::tangent_states(), in.poses, in.two_pass, noise, o);
    if (!r.identifiable) st.SkipWithError(r.reason.c_str());
    iterations = r.iterations;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(in.poses[0].size()));
  st.counters["solver_iterations"] = iterations;
}
BENCHMARK(BM_Refine)->Arg(3)->Arg(12)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace contactid
