// Issue 10's bars on insertions with realistic imperfections: compliant
// contacts (5 um), short bounces, and a rim contact that slides in c2 instead
// of the paper's pivot (the simulator's imperfections.hpp). The likelihood
// segmentation with estimation in the loop is measured beside the paper's
// R^2 method on the same logs; each test prints its figures, which
// docs/accuracy.md ("Realistic insertions") tabulates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "build_budget.hpp"
#include "contactid/estimate/task_options.hpp"
#include "contactid/segment/agreement.hpp"
#include "contactid/segment/segmentation.hpp"
#include "contactid/task/sample_durations.hpp"
#include "peg_support.hpp"

namespace contactid {
namespace {

const std::set<std::string> kContact = {"c1", "c2", "c23"};

sim::SimConfig imperfect(double rate, double noise_mm_deg, std::uint64_t seed) {
  sim::SimConfig c;
  c.rate = rate;
  c.position_noise = noise_mm_deg * 1e-3;
  c.orientation_noise = noise_mm_deg * sim::kDeg;
  c.compliance = 5e-6;
  c.bounce_rate = 0.5;
  c.rim_slip = 2e-4;
  c.seed = seed;
  return c;
}

// The example task with its durations in seconds (0.6 s windows, 0.2 s
// runs: the paper's 30 and 10 samples at 50 Hz), resolved at `rate`.
TaskConfig task_at(double rate, SegmentationMethod method) {
  TaskConfig task = test::example_task();
  task.segmentation.method = method;
  task.segmentation.window_seconds = 0.6;
  task.segmentation.min_segment_seconds = 0.2;
  // The example's penalty is set for 50 Hz: at 1 kHz and 0.1 mm, unscaled,
  // spurious runs of c2 and c3 took a quarter of c1 (agreement 73-76%).
  task.segmentation.switch_penalty_rate = 50.0;
  task.segmentation = at_sample_period(task.segmentation, 1.0 / rate);
  return task;
}

struct RunFigures {
  double agreement = 0.0;     ///< over samples labelled c1, c2, c23 (bounces are labelled free)
  bool all_matched = true;    ///< every phase boundary has an automatic one
  double worst_offset = 0.0;  ///< s, over the phase boundaries
  double worst_z = 0.0;       ///< largest |error| / std of the estimate
};

RunFigures run_one(const sim::SimResult& sim, const TaskConfig& task) {
  EstimationOptions est = estimation_options(task);
  est.window = 0;
  const auto setup = segmentation_setup(task, test::task_states(task), est);
  const SegmentationOutcome out = segment_and_estimate(setup, {to_matrices(sim.trajectory)});
  RunFigures f;
  f.agreement = compare_segmentations(out.states, {sim.trajectory.labels}).fraction_over(kContact);
  // Boundaries of the phases: a bounce is shorter than a segment may be, so it
  // is not a boundary the segmentation is asked to find.
  std::vector<std::string> phase(sim.trajectory.size());
  for (const auto& s : sim.truth.segments)
    std::fill(phase.begin() + static_cast<long>(s.first_index),
              phase.begin() + static_cast<long>(s.last_index) + 1, s.state);
  for (const auto& b : compare_segmentations(out.states, {phase}).boundaries) {
    if (!b.offset) {
      f.all_matched = false;
      continue;
    }
    f.worst_offset =
        std::max(f.worst_offset, std::abs(static_cast<double>(*b.offset)) / sim.config.rate);
  }
  for (const auto& [name, truth] : sim.truth.parameters) {
    const auto it = out.estimate.parameters.find(name);
    f.worst_z = it == out.estimate.parameters.end()
                    ? std::numeric_limits<double>::infinity()
                    : std::max(f.worst_z, std::abs(it->second.value - truth) / it->second.std);
  }
  return f;
}

struct Tally {
  int runs = 0, agreeing = 0, on_time = 0, unmatched = 0, within_3_std = 0;
  double agreement_sum = 0.0, worst_offset = 0.0;
  void add(const RunFigures& f) {
    ++runs;
    agreement_sum += f.agreement;
    agreeing += f.agreement >= 0.95;
    on_time += f.all_matched && f.worst_offset <= 0.1;
    unmatched += !f.all_matched;
    worst_offset = std::max(worst_offset, f.worst_offset);
    within_3_std += f.worst_z <= 3.0;
  }
  double mean_agreement() const { return agreement_sum / runs; }
};

void print(const char* scenario, const char* method, const Tally& t) {
  if (t.runs == 0) return;
  std::printf(
      "[ figures  ] %s, %s: agreement >= 95%% in %d of %d seeds (mean %.4f); boundaries all "
      "within 0.1 s in %d (worst %.3f s, %d runs with one unmatched); every parameter within "
      "3 std in %d\n",
      scenario, method, t.agreeing, t.runs, t.mean_agreement(), t.on_time, t.worst_offset,
      t.unmatched, t.within_3_std);
}

struct Comparison {
  Tally likelihood, paper;
};

// The paper's method on the first `paper_seeds` of the same logs (it fits
// every window from scratch, which at 1 kHz takes ~10 s a log).
Comparison compare_methods(double rate, double noise, int seeds, int paper_seeds) {
  Comparison c;
  const TaskConfig likelihood = task_at(rate, SegmentationMethod::likelihood);
  const TaskConfig paper = task_at(rate, SegmentationMethod::paper);
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto sim = sim::simulate(imperfect(rate, noise, static_cast<std::uint64_t>(seed)));
    c.likelihood.add(run_one(sim, likelihood));
    if (seed <= paper_seeds) c.paper.add(run_one(sim, paper));
  }
  return c;
}
Comparison compare_methods(double rate, double noise, int seeds) {
  return compare_methods(rate, noise, seeds, seeds);
}

const int kSeeds = test::for_this_build(30, 2);

// The bars that hold: agreement >= 95% in >= 90% of the seeds, every phase
// boundary found, the likelihood method ahead of the paper's. Issue 10's
// "boundaries within 0.1 s" holds in only part of the seeds (the figures
// say how many): the motion within 0.1 s of a boundary is below the noise,
// and at 0.02 mm the rim slip, 10 noise stds, delays the c1 -> c2 boundary
// by up to 0.24 s (docs/accuracy.md). `worst_offset_limit` guards what was
// measured, not the bar.
void expect_the_bars(const char* scenario, const Comparison& c, double worst_offset_limit) {
  print(scenario, "likelihood", c.likelihood);
  print(scenario, "paper", c.paper);
  if (test::kSanitizedBuild) return;
  EXPECT_GE(c.likelihood.agreeing, (9 * c.likelihood.runs + 9) / 10);
  EXPECT_EQ(c.likelihood.unmatched, 0);
  EXPECT_LE(c.likelihood.worst_offset, worst_offset_limit);
  if (c.paper.runs > 0) {
    EXPECT_GT(c.likelihood.mean_agreement(), c.paper.mean_agreement());
  }
}

TEST(Realistic, ImperfectInsertionsAt50Hz) {
  expect_the_bars("50 Hz, 0.05 mm / 0.05 deg", compare_methods(50.0, 0.05, kSeeds), 0.15);
}

TEST(Realistic, ImperfectInsertionsAt50HzWithLittleNoise) {
  expect_the_bars("50 Hz, 0.02 mm / 0.02 deg", compare_methods(50.0, 0.02, kSeeds), 0.3);
}

TEST(Realistic, ImperfectInsertionsAt50HzWithMuchNoise) {
  expect_the_bars("50 Hz, 0.1 mm / 0.1 deg", compare_methods(50.0, 0.1, kSeeds), 0.25);
}

// 0.6 s windows are 120 samples here, fitted at stride 4 (docs/segmentation.md).
TEST(Realistic, ImperfectInsertionsAt200Hz) {
  expect_the_bars("200 Hz, 0.05 mm / 0.05 deg", compare_methods(200.0, 0.05, kSeeds), 0.1);
}

// 1 kHz (600-sample windows at stride 20) with the most noise, where an
// unscaled switch penalty failed; 5 seeds, as each takes ~6 s.
TEST(Realistic, ImperfectInsertionsAt1kHzWithMuchNoise) {
  if (test::kSanitizedBuild) GTEST_SKIP() << "a minute per log under the sanitizers";
  expect_the_bars("1 kHz, 0.1 mm / 0.1 deg", compare_methods(1000.0, 0.1, 5, 0), 0.2);
}

}  // namespace
}  // namespace contactid
