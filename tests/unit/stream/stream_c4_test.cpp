// Contact c4 in the streaming mode: scored one sample at a time by its exact
// condition at the prior's values (segment/exact_scores.hpp), on the
// simulator's c4 probes.
#include <gtest/gtest.h>

#include <cstdio>

#include "contactid/stream/stream_engine.hpp"
#include "peg_support.hpp"

namespace contactid::stream {
namespace {

struct Decisions {
  std::size_t probe_samples = 0, probe_decided_c4 = 0, contact_samples = 0, contact_decided_c4 = 0;
};

// The exact probing log through the engine, the noise configured at 0.05 mm
// / 0.05 deg, every state's parameters held at the truth (1 um) when `prior`.
Decisions stream_probes(bool prior) {
  sim::SimConfig c;
  c.insertions = 3;
  c.c4_duration = 2.0;
  const sim::SimResult sim = sim::simulate(c);
  const TaskConfig task = test::task_with_c4();
  StreamSetup setup = stream_setup(task, test::task_states(task));
  setup.noise = PoseNoise{5e-5, 0.05 * sim::kDeg, 0};
  for (std::size_t s = 0; prior && s < setup.states.size(); ++s) {
    const StateModel& state = setup.states[s];
    const auto names =
        state.only_exact_conditions() ? state.exact_parameters() : state.global_parameters();
    for (const auto& name : names) {
      setup.fixed[s].values[name] = test::truth(sim, name);
      setup.fixed[s].covariance[name][name] = 1e-12;
    }
  }
  StreamEngine engine(std::move(setup));
  const auto& names = engine.setup().network.states;
  Decisions d;
  for (std::size_t i = 0; i < sim.trajectory.size(); ++i) {
    const std::string& decided = names[engine.push(to_matrix(sim.trajectory.samples[i])).state];
    const std::string& label = sim.trajectory.labels[i];
    if (label == "c4") {
      ++d.probe_samples;
      d.probe_decided_c4 += decided == "c4";
    } else if (label != "free") {
      ++d.contact_samples;
      d.contact_decided_c4 += decided == "c4";
    }
  }
  return d;
}

TEST(StreamC4, TheProbesAreDecidedC4AfterTheCausalLagWithThePriorsValues) {
  const Decisions d = stream_probes(true);
  ASSERT_EQ(d.probe_samples, 300u);  // three 2 s probes at 50 Hz
  ASSERT_GT(d.contact_samples, 1000u);
  std::printf("c4 probes streamed: %zu of %zu probe samples decided c4\n", d.probe_decided_c4,
              d.probe_samples);
  // One residual of log 3 per sample against the change's 50: the filter
  // enters c4 some 45 samples into each 100-sample probe.
  EXPECT_GE(d.probe_decided_c4, d.probe_samples / 3);
  EXPECT_EQ(d.contact_decided_c4, 0u);
}

TEST(StreamC4, WithoutThePriorsValuesC4IsNeverDecided) {
  const Decisions d = stream_probes(false);
  ASSERT_EQ(d.probe_samples, 300u);
  ASSERT_GT(d.contact_samples, 1000u);
  EXPECT_EQ(d.probe_decided_c4, 0u);
  EXPECT_EQ(d.contact_decided_c4, 0u);
}

}  // namespace
}  // namespace contactid::stream
