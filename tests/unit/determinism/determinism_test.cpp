// The same inputs and task give byte-identical RESULT.json and SEG.csv on
// every run, in both modes. The estimator runs single-threaded (the circle
// fit sets Ceres' num_threads to 1), so there is no thread count to vary;
// what can differ between runs is anything read from the clock, the
// environment, addresses or unordered containers, and this test catches it.
#include <gtest/gtest.h>

#include "cli_run.hpp"

namespace contactid::test {
namespace {

struct Outputs {
  std::string result;
  std::string segmentation;
};

Outputs run_once(const fs::path& folder, const std::string& mode_flags) {
  const fs::path result = folder / "RESULT.json", segmentation = folder / "SEG.csv";
  fs::remove(result);
  fs::remove(segmentation);
  const CommandRun run =
      run_estimate("--task " + quoted(kExampleDir / "task.yaml") + " --input " +
                       quoted(kExampleDir / "insertion.csv") + mode_flags + " --output " +
                       quoted(result) + " --segmentation " + quoted(segmentation),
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

}  // namespace
}  // namespace contactid::test
