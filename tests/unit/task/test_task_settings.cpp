// Range and type checks of the values in parameters:, segmentation: and
// estimation:, each reported with its line and the violated rule.
#include <gtest/gtest.h>

#include <ostream>

#include "task_test_util.hpp"

namespace contactid {
namespace {

using test::example_text;
using test::line_with;
using test::parse_failure;
using test::replaced;

using test::BadLine;
using test::TaskBadLine;

// Defined once for the instantiations of every block's test file.
TEST_P(TaskBadLine, IsReportedAtItsLine) {
  const BadLine& c = GetParam();
  EXPECT_ONLY_PROBLEM_AT(replaced(example_text(), c.original, c.changed), c.changed, c.reason);
}

INSTANTIATE_TEST_SUITE_P(
    Settings, TaskBadLine,
    testing::Values(
        BadLine{"window: 30", "window: \"abc\"",
                "segmentation.window: expected an integer, got 'abc'"},
        BadLine{"window: 30", "window: 2.5", "segmentation.window: expected an integer, got '2.5'"},
        BadLine{"window: 30", "window: 1",
                "segmentation.window: a window needs at least 2 samples (got 1)"},
        BadLine{"window: 30", "window: -4", "segmentation.window: a window needs at least 2"},
        BadLine{"window: 30", "window_seconds: -0.5",
                "segmentation.window_seconds: must be positive (got -0.5)"},
        BadLine{"min_segment_samples: 10", "min_segment_seconds: 0",
                "segmentation.min_segment_seconds: must be positive (got 0)"},
        BadLine{"alignment: centered", "alignment: middle",
                "segmentation.alignment: expected one of centered, trailing, leading, got "
                "'middle'"},
        BadLine{"r2_threshold: 0.99", "r2_threshold: 1.5",
                "segmentation.r2_threshold: must be in (0, 1] (got 1.5)"},
        BadLine{"r2_threshold: 0.99", "r2_threshold: 0",
                "segmentation.r2_threshold: must be in (0, 1] (got 0)"},
        BadLine{"r2_threshold: 0.99", "r2_threshold: high",
                "segmentation.r2_threshold: expected a finite number, got 'high'"},
        BadLine{"condition_limit: 1.0e4", "condition_limit: 0.5",
                "segmentation.condition_limit: must be at least 1"},
        BadLine{"condition_limit: 1.0e4", "condition_limit: .inf",
                "segmentation.condition_limit: expected a finite number"},
        BadLine{"estimator: tls", "estimator: svd",
                "segmentation.estimator: expected one of ls, tls, iv, got 'svd'"},
        BadLine{"min_segment_samples: 10", "min_segment_samples: 0",
                "segmentation.min_segment_samples: must be at least 1 (got 0)"},
        BadLine{"estimator: iv ", "estimator: [iv] ",
                "estimation.estimator: expected one of ls, tls, iv, got a list"},
        BadLine{"method: likelihood", "method: hmm",
                "segmentation.method: expected one of likelihood, paper, got 'hmm'"},
        BadLine{"switch_penalty: 50.0", "switch_penalty: -1",
                "segmentation.switch_penalty: must be at least 0 (got -1)"},
        BadLine{"# switch_penalty_rate: 50", "switch_penalty_rate: 0",
                "segmentation.switch_penalty_rate: must be positive (got 0)"},
        BadLine{"# switch_penalty_rate: 50", "switch_penalty_rate: fast",
                "segmentation.switch_penalty_rate: expected a finite number, got 'fast'"},
        BadLine{"outlier_scale: 3.0", "outlier_scale: 1",
                "segmentation.outlier_scale: must be greater than 1 (got 1)"},
        BadLine{"residual_cap: 25.0", "residual_cap: 0",
                "segmentation.residual_cap: must be positive (got 0)"},
        BadLine{"lift_off_cost: 3.0", "lift_off_cost: -1",
                "segmentation.lift_off_cost: must be at least 0 (got -1)"},
        BadLine{"lift_off_cost: 3.0", "lift_off_cost: .inf",
                "segmentation.lift_off_cost: expected a finite number, got '.inf'"},
        BadLine{"onset_reach_seconds: 0.4", "onset_reach_seconds: -0.1",
                "segmentation.onset_reach_seconds: must be at least 0 (got -0.1)"},
        BadLine{"onset_reach_seconds: 0.4", "onset_reach_seconds: .nan",
                "segmentation.onset_reach_seconds: expected a finite number, got '.nan'"},
        BadLine{"boundaries: posterior_median", "boundaries: viterbi",
                "segmentation.boundaries: expected one of posterior_median, most_likely, got "
                "'viterbi'"},
        BadLine{"max_iterations: 10", "max_iterations: 0",
                "segmentation.max_iterations: must be at least 1 (got 0)"},
        BadLine{"proposal_support_windows: 200", "proposal_support_windows: -1",
                "segmentation.proposal_support_windows: must be at least 0 (got -1)"},
        BadLine{"proposal_support_windows: 200", "proposal_support_windows: all",
                "segmentation.proposal_support_windows: expected an integer, got 'all'"},
        BadLine{"# noise:", "noise: {position_std: 0.0001}", "noise: missing 'orientation_std'"},
        BadLine{"# noise:", "noise: {position_std: -1, orientation_std: 0.001}",
                "noise.position_std: must be positive (got -1)"},
        BadLine{"# noise:", "noise: {position_std: 1.0e-4, orientation_std: 1.0e-3, bias: 0}",
                "noise.bias: unknown key 'bias'"},
        BadLine{"rank_tolerance: 1.0e-9", "rank_tolerance: 1",
                "estimation.rank_tolerance: must be in (0, 1) (got 1)"},
        BadLine{"max_std: 1.0", "max_std: -1", "estimation.max_std: must be positive (got -1)"},
        BadLine{"outlier_threshold: 8", "outlier_threshold: 2",
                "estimation.outlier_threshold: must be 0 (no screening) or at least 3 (fewer "
                "noise stds flag clean samples) (got 2)"},
        BadLine{"peg_length:     {min: 0.0, max: 1.0}", "peg_length: {min: 2.0, max: 1.0}",
                "parameters.peg_length: min (2) is greater than max (1)"},
        BadLine{"peg_length:     {min: 0.0, max: 1.0}", "peg_length: {min: zero}",
                "parameters.peg_length.min: expected a finite number, got 'zero'"},
        BadLine{"peg_length:     {min: 0.0, max: 1.0}", "peg_length: 0.1",
                "parameters.peg_length: expected a mapping, got '0.1'"},
        BadLine{"    radius: hole_radius", "    radius: hole_radius_mm",
                "estimation.circle_fit.radius: unknown parameter 'hole_radius_mm'; declared "
                "under parameters: peg_radius, peg_length"},
        BadLine{"    center_y: hole_center_y", "    center_y: hole_center_x",
                "estimation.circle_fit.center_y: parameter 'hole_center_x' is already a result"}),
    test::bad_line_name);

TEST(TaskSettings, SectionThatIsNotAMapping) {
  const std::string text =
      example_text().substr(0, example_text().find("segmentation:")) + "segmentation: fast\n";
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "segmentation: fast"),
                 "segmentation: expected a mapping, got 'fast'");
}

TEST(TaskSettings, CircleFitNeedsAllItsFields) {
  const std::string text = replaced(example_text(), "    radius: hole_radius\n", "");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  circle_fit:"), "estimation.circle_fit: missing 'radius'");
}

TEST(TaskSettings, BoundaryValuesAreAccepted) {
  std::string text = replaced(example_text(), "r2_threshold: 0.99", "r2_threshold: 1");
  text = replaced(text, "window: 30", "window: 2");
  text = replaced(text, "condition_limit: 1.0e4", "condition_limit: 1");
  text = replaced(text, "min_segment_samples: 10", "min_segment_samples: 1");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(c.segmentation.r2_threshold, 1.0);
  EXPECT_EQ(c.segmentation.window, 2u);
  EXPECT_EQ(c.segmentation.condition_limit, 1.0);
  EXPECT_EQ(c.segmentation.min_segment_samples, 1u);
}

TEST(TaskSettings, DurationsInSecondsAreRead) {
  std::string text = replaced(example_text(), "window: 30", "window_seconds: 0.6");
  text = replaced(text, "min_segment_samples: 10", "min_segment_seconds: 0.2");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(c.segmentation.window_seconds, 0.6);
  EXPECT_EQ(c.segmentation.min_segment_seconds, 0.2);
  EXPECT_EQ(c.line_of("segmentation.window_seconds"), line_with(text, "window_seconds: 0.6"));
}

TEST(TaskSettings, TheSwitchPenaltysRateIsRead) {
  const std::string text = replaced(example_text(), "switch_penalty: 50.0",
                                    "switch_penalty: 40\n  switch_penalty_rate: 50");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(c.segmentation.switch_penalty, 40.0);
  EXPECT_EQ(c.segmentation.switch_penalty_rate, 50.0);
  EXPECT_FALSE(parse_task_config(example_text(), "x.yaml").segmentation.switch_penalty_rate);
}

TEST(TaskSettings, ADurationInSamplesAndInSecondsIsAnError) {
  const std::string text =
      replaced(example_text(), "window: 30", "window: 30\n  window_seconds: 0.6");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "window_seconds: 0.6"),
                 "segmentation.window_seconds: give either 'window' (samples) or "
                 "'window_seconds', not both");
  EXPECT_EQ(test::problem_count(f->what), 1u) << f->what;
}

}  // namespace
}  // namespace contactid
