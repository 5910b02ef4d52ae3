// The same inputs and task give byte-identical RESULT.json and SEG.csv on
// every run, in both modes, and for any --threads: the scoring and the
// estimation's independent pieces run in parallel (parallel_for), each
// writing only its own result, combined in a fixed order; Ceres runs
// single-threaded. What could differ between runs is anything read from the
// clock, the environment, addresses, unordered containers or the order in
// which threads finish, and this test catches it.
#include <gtest/gtest.h>

#include "cli_run.hpp"

namespace contactid::test {
namespace {

struct Outputs {
  std::string result;
  std::string segmentation;
};

// The example log, and with `trials` > 1 the same log again as further
// trials (so that inputs after the first are scored too).
std::string inputs(int trials) {
  std::string out;
  for (int k = 0; k < trials; ++k) out += " --input " + quoted(kExampleDir / "insertion.csv");
  return out;
}

Outputs run_once(const fs::path& folder, const std::string& mode_flags, int trials = 1) {
  const fs::path result = folder / "RESULT.json", segmentation = folder / "SEG.csv";
  fs::remove(result);
  fs::remove(segmentation);
  const CommandRun run =
      run_estimate("--task " + quoted(kExampleDir / "task.yaml") + inputs(trials) + mode_flags +
                       " --output " + quoted(result) + " --segmentation " + quoted(segmentation),
                   folder);
  EXPECT_EQ(run.code, 0) << run.output;
  return {read_text(result), read_text(segmentation)};
}

void expect_identical_runs(const std::string& mode_flags) {
  const fs::path folder = test_folder("determinism");
  const Outputs first = run_once(folder, mode_flags);
  const Outputs second = run_once(folder, mode_flags);
  ASSERT_FALSE(first.result.empty());
  ASSERT_FALSE(first.segmentation.empty());
  // EXPECT_TRUE, not EXPECT_EQ: a diff of two whole JSON files is unreadable.
  EXPECT_TRUE(first.result == second.result) << "RESULT.json differs between runs";
  EXPECT_TRUE(first.segmentation == second.segmentation) << "SEG.csv differs between runs";
}

TEST(Determinism, LabelledRunsAreByteIdentical) { expect_identical_runs(" --use-labels"); }

TEST(Determinism, AutomaticRunsAreByteIdentical) { expect_identical_runs(""); }

void expect_the_same_for_any_thread_count(const std::string& mode_flags, int trials) {
  const fs::path folder = test_folder("determinism_threads");
  const Outputs one = run_once(folder, mode_flags + " --threads 1", trials);
  ASSERT_FALSE(one.result.empty());
  for (const char* threads : {"2", "3"}) {
    const Outputs many = run_once(folder, mode_flags + " --threads " + threads, trials);
    EXPECT_TRUE(one.result == many.result) << "RESULT.json differs with --threads " << threads;
    EXPECT_TRUE(one.segmentation == many.segmentation)
        << "SEG.csv differs with --threads " << threads;
  }
}

TEST(Determinism, AutomaticRunsAreTheSameForAnyThreadCount) {
  expect_the_same_for_any_thread_count("", 2);
}

TEST(Determinism, LabelledRunsAreTheSameForAnyThreadCount) {
  expect_the_same_for_any_thread_count(" --use-labels", 2);
}

}  // namespace
}  // namespace contactid::test
