// segmentation.window_stride and window_stride_seconds: read, range checked
// with their line, exclusive of each other, and resolved to samples as the
// other durations are.
#include <gtest/gtest.h>

#include <ostream>

#include "contactid/estimate/task_options.hpp"
#include "contactid/task/sample_durations.hpp"
#include "task_test_util.hpp"

namespace contactid {
namespace {

using test::example_text;
using test::line_with;
using test::parse_failure;
using test::replaced;

// The example's commented-out stride line, given a value.
std::string with_stride(const std::string& line) {
  return replaced(example_text(), "# window_stride: 1", line);
}

TEST(TaskStride, AbsentLeavesTheDefaultToTheWindow) {
  const TaskConfig c = parse_task_config(example_text(), "x.yaml");
  EXPECT_FALSE(c.segmentation.window_stride.has_value());
  EXPECT_FALSE(c.segmentation.window_stride_seconds.has_value());
  EXPECT_EQ(window_stride_of(c.segmentation), 1u);
}

TEST(TaskStride, InSamplesIsRead) {
  const std::string text = with_stride("window_stride: 4");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(c.segmentation.window_stride, 4u);
  EXPECT_EQ(window_stride_of(c.segmentation), 4u);
  EXPECT_EQ(c.line_of("segmentation.window_stride"), line_with(text, "window_stride: 4"));
}

TEST(TaskStride, AStrideBeyondTheWindowIsTheWindow) {
  // The scoring fits a window every stride samples: any longer and samples
  // between windows would be in none, and the report would space its
  // per-window estimates differently from the scoring.
  const TaskConfig c = parse_task_config(with_stride("window_stride: 500"), "x.yaml");
  EXPECT_EQ(c.segmentation.window, 30u);
  EXPECT_EQ(window_stride_of(c.segmentation), 30u);
  EXPECT_EQ(estimation_options(c).window_stride, 30u);
}

TEST(TaskStride, InSecondsIsResolvedAtTheRate) {
  std::string text = with_stride("window_stride_seconds: 0.01");
  text = replaced(text, "window: 30", "window_seconds: 0.6");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(c.segmentation.window_stride_seconds, 0.01);
  EXPECT_EQ(c.line_of("segmentation.window_stride_seconds"),
            line_with(text, "window_stride_seconds: 0.01"));
  const SegmentationSettings at1k = at_sample_period(c.segmentation, 0.001);
  EXPECT_EQ(at1k.window, 600u);
  EXPECT_EQ(window_stride_of(at1k), 10u);
  // Rounded to the nearest count, never below one sample.
  EXPECT_EQ(window_stride_of(at_sample_period(c.segmentation, 0.004)), 3u);
  EXPECT_EQ(window_stride_of(at_sample_period(c.segmentation, 0.05)), 1u);
}

TEST(TaskStride, DefaultFollowsAWindowInSeconds) {
  const std::string text = replaced(example_text(), "window: 30", "window_seconds: 0.6");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(window_stride_of(at_sample_period(c.segmentation, 0.02)), 1u);    // 30 samples
  EXPECT_EQ(window_stride_of(at_sample_period(c.segmentation, 0.002)), 10u);  // 300
  EXPECT_EQ(window_stride_of(at_sample_period(c.segmentation, 0.001)), 20u);  // 600
  EXPECT_NE(describe_durations(at_sample_period(c.segmentation, 0.001), 0.001)
                .find("window 600 samples, segments of at least 10 samples, window fits every 20 "
                      "samples"),
            std::string::npos);
}

struct BadStride {
  const char* line;    // replaces the example's commented-out stride line
  const char* reason;  // what the message must say, after "file:line: "
};

// The test's name in ctest: the changed line, not the struct's bytes (its
// pointers differ from build to build).
void PrintTo(const BadStride& c, std::ostream* out) { *out << c.line; }

class TaskStrideBadValue : public testing::TestWithParam<BadStride> {};

TEST_P(TaskStrideBadValue, IsReportedAtItsLine) {
  const BadStride& c = GetParam();
  EXPECT_ONLY_PROBLEM_AT(with_stride(c.line), c.line, c.reason);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TaskStrideBadValue,
    testing::Values(
        BadStride{"window_stride: 0", "segmentation.window_stride: must be at least 1 (got 0)"},
        BadStride{"window_stride: -3", "segmentation.window_stride: must be at least 1 (got -3)"},
        BadStride{"window_stride: 2.5",
                  "segmentation.window_stride: expected an integer, got '2.5'"},
        BadStride{"window_stride: every",
                  "segmentation.window_stride: expected an integer, got 'every'"},
        BadStride{"window_stride_seconds: 0",
                  "segmentation.window_stride_seconds: must be positive (got 0)"},
        BadStride{"window_stride_seconds: -0.02",
                  "segmentation.window_stride_seconds: must be positive (got -0.02)"},
        BadStride{"window_stride_seconds: fast",
                  "segmentation.window_stride_seconds: expected a finite number, got 'fast'"}));

TEST(TaskStride, InSamplesAndInSecondsIsAnError) {
  const std::string text = with_stride("window_stride: 20\n  window_stride_seconds: 0.02");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "window_stride_seconds: 0.02"),
                 "segmentation.window_stride_seconds: give either 'window_stride' (samples) or "
                 "'window_stride_seconds', not both");
  EXPECT_EQ(test::problem_count(f->what), 1u) << f->what;
  EXPECT_EQ(f->line, line_with(text, "window_stride_seconds: 0.02"));
  EXPECT_EQ(f->file, test::kSource);
}

// The per-window estimates of RESULT.json's `windows` are made at the
// scoring's stride, window and stride resolved at the rate first.
TEST(TaskStride, TheReportsWindowEstimatesTakeTheStride) {
  const TaskConfig example = parse_task_config(example_text(), "x.yaml");
  EXPECT_EQ(estimation_options(example).window, 30u);
  EXPECT_EQ(estimation_options(example).window_stride, 1u);
  TaskConfig fast =
      parse_task_config(replaced(example_text(), "window: 30", "window_seconds: 0.6"), "x.yaml");
  fast.segmentation = at_sample_period(fast.segmentation, 0.001);
  EXPECT_EQ(estimation_options(fast).window, 600u);
  EXPECT_EQ(estimation_options(fast).window_stride, 20u);
  const TaskConfig given = parse_task_config(with_stride("window_stride: 4"), "x.yaml");
  EXPECT_EQ(estimation_options(given).window_stride, 4u);
}

}  // namespace
}  // namespace contactid
