// The simulator's c4 probes (SimConfig::c4_duration), segmented by the true
// labels, refined beside the rows as the default task does: c4 has no rows,
// so it takes part by its exact condition whatever `exact_conditions` says,
// joins from the refinement of the other states, and is instrumented with its
// Jacobian at the neighbours' pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "build_budget.hpp"
#include "noisy_insertion.hpp"
#include "refine_support.hpp"

namespace contactid::test {
namespace {

std::vector<StateModel> states_with_c4() {
  std::vector<StateModel> states = tangent_states();
  states.push_back(state("c4", {{"c4", "c4_exact", "fixed_in_object"}}));
  return states;
}

struct ProbedRun {
  sim::SimResult sim;
  std::vector<std::vector<PoseMatrix>> poses;
  EstimationResult start;
};

ProbedRun probed(std::uint64_t seed) {
  sim::SimConfig c = noisy_insertion(seed, 3);
  c.c4_duration = 2.0;
  ProbedRun run{sim::simulate(c), {}, {}};
  run.poses = {to_matrices(run.sim.trajectory)};
  run.start = estimate_segments(states_with_c4(), run.poses,
                                segments_from_labels({run.sim.trajectory}), labelled_options());
  return run;
}

bool has_note(const RefinementResult& r, const std::string& prefix) {
  return std::any_of(r.notes.begin(), r.notes.end(),
                     [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
}

TEST(RefineC4, TheProbesJoinFromTheOthersAnswerAndAreInstrumented) {
  // Seeds 18 and 30: from the two-pass start the solver stepped where probe
  // samples were undefined and stalled (no refinement, before 2026-12-24).
  for (const std::uint64_t seed : {18u, 30u}) {
    const ProbedRun run = probed(seed);
    const RefinementResult r =
        refine(states_with_c4(), run.poses, run.start, default_noise(), refinement_options());
    ASSERT_TRUE(r.identifiable) << seed << ": " << r.reason;
    EXPECT_TRUE(r.converged) << seed;
    EXPECT_EQ(r.exact_states, std::vector<std::string>{"c4"}) << seed;
    EXPECT_TRUE(has_note(r, "the states with only exact conditions joined")) << seed;
    EXPECT_TRUE(has_note(r, "instrumented (the neighbours' rows and poses")) << seed;
    for (const auto& name : peg_parameters()) {
      const auto& p = r.parameters.at(name);
      EXPECT_LT(std::abs(p.value - truth(run.sim, name)), 3.0 * p.std) << seed << " " << name;
      // The two-pass value it started from, not the other states' answer.
      EXPECT_EQ(p.start, run.start.parameters.at(name).value) << seed << " " << name;
    }
  }
}

TEST(RefineC4, TheInstrumentsRemoveTheLeastSquaresBiasOfThePegAndHoleRadius) {
  // Least squares on c4 puts r and R_h +0.26 std off on average over 100
  // seeds (docs/accuracy.md); the instruments, -0.02. Paired on the same
  // logs the shift is steady from seed to seed.
  const std::uint64_t seeds = for_this_build<std::uint64_t>(12, 2);
  RefinementOptions least_squares = refinement_options();
  least_squares.instruments = false;
  double shift = 0.0, instrumented = 0.0;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const ProbedRun run = probed(seed);
    const RefinementResult iv =
        refine(states_with_c4(), run.poses, run.start, default_noise(), refinement_options());
    const RefinementResult ls =
        refine(states_with_c4(), run.poses, run.start, default_noise(), least_squares);
    ASSERT_TRUE(iv.identifiable && ls.identifiable) << seed;
    for (const char* name : {"peg_radius", "hole_radius"}) {
      const double t = truth(run.sim, name);
      const double z_iv = (iv.parameters.at(name).value - t) / iv.parameters.at(name).std;
      const double z_ls = (ls.parameters.at(name).value - t) / ls.parameters.at(name).std;
      shift += (z_ls - z_iv) / (2.0 * static_cast<double>(seeds));
      instrumented += z_iv / (2.0 * static_cast<double>(seeds));
    }
  }
  std::printf(
      "least squares minus instrumented, mean over %llu seeds: %+.3f std of r and R_h; "
      "instrumented mean %+.3f\n",
      static_cast<unsigned long long>(seeds), shift, instrumented);
  EXPECT_GT(shift, 0.15);
  // And the instrumented answer itself unbiased: its mean z within 3 of its
  // std over the seeds (r's and R_h's errors move together within a seed, so
  // a seed counts once).
  EXPECT_LT(std::abs(instrumented), 3.0 / std::sqrt(static_cast<double>(seeds)));
}

}  // namespace
}  // namespace contactid::test
