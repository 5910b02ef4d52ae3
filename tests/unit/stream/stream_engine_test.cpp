// The streaming engine on the simulator's insertions: the causal decision
// against the labels (with the lag a causal decision must have at a
// boundary, measured), and the running estimates against the truth.
#include "contactid/stream/stream_engine.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "contactid/estimate/task_options.hpp"
#include "peg_support.hpp"

namespace contactid::stream {
namespace {

using test::example_task;

struct StreamRun {
  std::vector<std::string> states;      ///< the decision per sample
  std::vector<double> label_posterior;  ///< the posterior of the labelled state
  std::map<std::string, ParameterEstimate> estimates;
};

StreamRun stream(const Trajectory& trajectory, StreamSetup setup) {
  StreamEngine engine(std::move(setup));
  StreamRun run;
  const auto& names = engine.setup().network.states;
  std::vector<std::size_t> decided;
  for (const auto& s : trajectory.samples) {
    const StreamStep& step = engine.push(to_matrix(s));
    decided.push_back(step.warming_up ? engine.setup().network.initial : step.state);
  }
  EXPECT_TRUE(engine.finish());
  for (std::size_t i = 0; i < decided.size(); ++i) run.states.push_back(names[decided[i]]);
  run.estimates = engine.estimates();
  return run;
}

struct LagReport {
  std::size_t worst_lag = 0;          ///< samples from a true boundary to the stream's change
  std::size_t disagreements_far = 0;  ///< disagreeing samples more than `window` from a boundary
  std::size_t samples_far = 0;
};

// For every true boundary, the samples until the streamed state takes the
// new label; and the disagreements away from every boundary.
LagReport lag_report(const std::vector<std::string>& streamed,
                     const std::vector<std::string>& labels, std::size_t far) {
  LagReport r;
  std::vector<std::size_t> boundaries;
  for (std::size_t i = 1; i < labels.size(); ++i)
    if (labels[i] != labels[i - 1]) boundaries.push_back(i);
  for (std::size_t b : boundaries) {
    std::size_t lag = 0;
    while (b + lag < labels.size() && streamed[b + lag] != labels[b]) ++lag;
    r.worst_lag = std::max(r.worst_lag, lag);
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    bool near = false;
    for (std::size_t b : boundaries) near = near || (i + far >= b && i < b + far);
    if (near) continue;
    ++r.samples_far;
    r.disagreements_far += streamed[i] != labels[i];
  }
  return r;
}

FixedValues truth_within(const sim::SimResult& sim, double std) {
  FixedValues fixed;
  for (const auto& [name, value] : sim.truth.parameters) {
    fixed.values[name] = value;
    fixed.covariance[name][name] = std * std;
  }
  return fixed;
}

StreamSetup example_setup() {
  return stream_setup(example_task(), test::task_states(example_task()));
}

// On the exact 3-insertion log: no state is entered more than 55 samples
// late (measured: 50), and every sample further than 60 from a boundary is right.
void expect_bounded_lag(const sim::SimResult& sim, const StreamSetup& setup, const char* what) {
  const StreamRun run = stream(sim.trajectory, setup);
  const LagReport r = lag_report(run.states, sim.trajectory.labels, 60);
  std::cout << "exact, 3 insertions, " << what << ": worst lag " << r.worst_lag << " samples; "
            << r.disagreements_far << " of " << r.samples_far
            << " samples more than 60 from a boundary disagree\n";
  EXPECT_LE(r.worst_lag, 55u);
  EXPECT_EQ(r.disagreements_far, 0u);
}

// The causal lag: entering a state costs switch_penalty (50), which the
// filter only pays once the new state's evidence since the boundary exceeds
// it: c1 gains log(3) per sample (one row), so about 45 samples. Measured
// here: see the printout and docs/streaming.md.
TEST(StreamEngine, ExactInsertionWithKnownGlobalsFollowsTheLabelsWithABoundedCausalLag) {
  sim::SimConfig c;
  c.insertions = 3;
  const auto sim = sim::simulate(c);
  StreamSetup setup = example_setup();
  setup.fixed.assign(setup.states.size(), truth_within(sim, 1e-5));
  expect_bounded_lag(sim, setup, "globals known");
}

TEST(StreamEngine, ExactInsertionWithoutPriorFollowsTheLabelsAwayFromTheBoundaries) {
  sim::SimConfig c;
  c.insertions = 3;
  const auto sim = sim::simulate(c);
  expect_bounded_lag(sim, example_setup(), "globals fitted per window");
}

TEST(StreamEngine, EstimatesOnTheExactInsertionReachTheTruth) {
  sim::SimConfig c;
  c.insertions = 3;
  const auto sim = sim::simulate(c);
  for (const bool prior : {false, true}) {
    StreamSetup setup = example_setup();
    if (prior) setup.fixed.assign(setup.states.size(), truth_within(sim, 1e-4));
    const StreamRun run = stream(sim.trajectory, setup);
    for (const auto& [name, truth] : sim.truth.parameters) {
      const auto it = run.estimates.find(name);
      if (it == run.estimates.end()) continue;  // the hole: a circle fit, offline only
      EXPECT_NEAR(it->second.value, truth, 1e-9) << name << " from " << it->second.source;
    }
    for (const char* name : {"peg_radius", "peg_length", "surface_height"})
      EXPECT_TRUE(run.estimates.count(name)) << name;
  }
}

}  // namespace
}  // namespace contactid::stream
