// The `estimation.refinement:` block: its defaults, its values read, every bad
// key or value reported at its line, and the RefinementOptions made from it.
#include <gtest/gtest.h>

#include <limits>
#include <numbers>
#include <ostream>

#include "contactid/estimate/task_options.hpp"
#include "task_test_util.hpp"

namespace contactid {
namespace {

using test::example_text;
using test::line_with;
using test::parse_failure;
using test::replaced;

// The example's block as written in examples/peg_in_hole/task.yaml.
constexpr const char* kEnabled = "    enabled: true";
constexpr const char* kHuber = "    huber_scale: 3.0";
constexpr const char* kIterations = "    max_iterations: 100";
constexpr const char* kMisfit = "    misfit_limit: 4.0";
constexpr const char* kGraspTilt = "    grasp_tilt: false";
constexpr const char* kExact = "    exact_conditions: false";
constexpr const char* kEnvironmentTilt = "    environment_tilt: false";
constexpr const char* kPivot = "    tilt_pivot: [hole_center_x, hole_center_y, surface_height]";
constexpr const char* kSearch = "    tilt_search_deg: 0";
constexpr const char* kSearchStep = "    tilt_search_step_deg: 1";
constexpr const char* kMargin = "    boundary_margin_seconds: 0.1";

/// The example without its refinement block (the defaults apply).
std::string without_refinement_block() {
  const std::string text = example_text();
  const std::size_t at = text.find("  refinement:");
  EXPECT_NE(at, std::string::npos) << "the example has no refinement block";
  return text.substr(0, at);
}

TEST(TaskRefinement, DefaultsWhenTheBlockIsAbsent) {
  const TaskConfig c = parse_task_config(without_refinement_block(), "x.yaml");
  EXPECT_TRUE(c.estimation.refinement.enabled);
  EXPECT_EQ(c.estimation.refinement.boundary_margin_seconds, 0.1);
  EXPECT_EQ(c.estimation.refinement.huber_scale, 3.0);
  EXPECT_EQ(c.estimation.refinement.max_iterations, 100);
}

TEST(TaskRefinement, AnEmptyBlockKeepsTheDefaults) {
  const TaskConfig c = parse_task_config(without_refinement_block() + "  refinement:\n", "x.yaml");
  EXPECT_TRUE(c.estimation.refinement.enabled);
  EXPECT_EQ(c.estimation.refinement.huber_scale, 3.0);
  EXPECT_EQ(c.estimation.refinement.max_iterations, 100);
}

TEST(TaskRefinement, ValuesAreReadWithTheirLines) {
  std::string text = replaced(example_text(), kEnabled, "    enabled: false");
  text = replaced(text, kHuber, "    huber_scale: 0");
  text = replaced(text, kIterations, "    max_iterations: 1");
  text = replaced(text, kMargin, "    boundary_margin_seconds: 0");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(c.estimation.refinement.boundary_margin_seconds, 0.0);  // boundary: no margin
  EXPECT_EQ(refinement_options(c).boundary_margin, 0.0);
  EXPECT_FALSE(c.estimation.refinement.enabled);
  EXPECT_EQ(c.estimation.refinement.huber_scale, 0.0);  // boundary: plain least squares
  EXPECT_EQ(c.estimation.refinement.max_iterations, 1);
  EXPECT_EQ(c.line_of("estimation.refinement"), line_with(text, "  refinement:"));
  EXPECT_EQ(c.line_of("estimation.refinement.huber_scale"), line_with(text, "huber_scale: 0"));
}

TEST(TaskRefinement, YamlSpellingsOfTrueAndFalseAreAccepted) {
  for (const auto& [spelling, expected] :
       {std::pair{"True", true}, std::pair{"FALSE", false}, std::pair{"false", false}}) {
    const TaskConfig c = parse_task_config(
        replaced(example_text(), kEnabled, std::string("    enabled: ") + spelling), "x.yaml");
    EXPECT_EQ(c.estimation.refinement.enabled, expected) << spelling;
  }
}

using test::BadLine;
using test::TaskBadLine;

// The test itself is in test_task_settings.cpp.
INSTANTIATE_TEST_SUITE_P(
    Refinement, TaskBadLine,
    testing::Values(
        BadLine{kEnabled, "    enabled: yes",
                "estimation.refinement.enabled: expected true or false, got 'yes'"},
        BadLine{kEnabled, "    enabled: 1",
                "estimation.refinement.enabled: expected true or false, got '1'"},
        BadLine{kEnabled, "    enabled: [true]",
                "estimation.refinement.enabled: expected true or false, got a list"},
        BadLine{kHuber, "    huber_scale: -0.5",
                "estimation.refinement.huber_scale: must be at least 0 (0: plain least "
                "squares) (got -0.5)"},
        BadLine{kHuber, "    huber_scale: .nan",
                "estimation.refinement.huber_scale: expected a finite number"},
        BadLine{kHuber, "    huber_scale: wide",
                "estimation.refinement.huber_scale: expected a finite number, got 'wide'"},
        BadLine{kIterations, "    max_iterations: 0",
                "estimation.refinement.max_iterations: must be at least 1 (got 0)"},
        BadLine{kIterations, "    max_iterations: 2.5",
                "estimation.refinement.max_iterations: expected an integer, got '2.5'"},
        BadLine{kIterations, "    max_iterations: 3000000000",
                "estimation.refinement.max_iterations: must be at most 2147483647"},
        BadLine{kIterations, "    max_iteration: 100",
                "estimation.refinement.max_iteration: unknown key 'max_iteration'; did you mean "
                "'max_iterations'? (allowed: enabled, huber_scale, max_iterations, "
                "misfit_limit, instruments, exact_conditions, grasp_tilt, environment_tilt, "
                "tilt_pivot, "
                "tilt_search_deg, tilt_search_step_deg, boundary_margin_seconds)"},
        BadLine{kMargin, "    boundary_margin_seconds: -0.1",
                "estimation.refinement.boundary_margin_seconds: must be from 0 (no margin) to "
                "60 seconds (got -0.1)"},
        BadLine{kMargin, "    boundary_margin_seconds: .inf",
                "estimation.refinement.boundary_margin_seconds: expected a finite number"},
        BadLine{kSearch, "    tilt_search_deg: 12",
                "estimation.refinement.tilt_search_deg: must be from 0 (no search) to 10 "
                "degrees (got 12)"},
        BadLine{kSearchStep, "    tilt_search_step_deg: 0",
                "estimation.refinement.tilt_search_step_deg: must be from 0.05 to 10 degrees "
                "(got 0)"},
        BadLine{kMisfit, "    misfit_limit: 1.0",
                "estimation.refinement.misfit_limit: must be above 1 (chi2/dof is 1 when the "
                "noise model holds) (got 1)"},
        BadLine{kPivot, "    tilt_pivot: [hole_center_x, hole_center_y]",
                "estimation.refinement.tilt_pivot: expected the names of 3 parameters (the "
                "pivot's x, y and z), not 2"},
        BadLine{kPivot, "    tilt_pivot: [hole_center_x, hole_center_y, table_height]",
                "estimation.refinement.tilt_pivot: unknown parameter 'table_height'; declared "
                "under parameters: peg_radius, peg_length, surface_height, hole_center_x, "
                "hole_center_y, hole_radius"},
        BadLine{kGraspTilt, "    grasp_tilt: sometimes", "estimation.refinement.grasp_tilt"},
        BadLine{kExact, "    exact_conditions: 1.5", "estimation.refinement.exact_conditions"},
        BadLine{kIterations, "    solver: dense",
                "estimation.refinement.solver: unknown key 'solver'"}),
    test::bad_line_name);

TEST(TaskRefinement, ABlockThatIsNotAMapping) {
  const std::string text = without_refinement_block() + "  refinement: on\n";
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "refinement: on"),
                 "estimation.refinement: expected a mapping, got 'on'");
}

TEST(TaskRefinement, EveryBadValueOfTheBlockIsReportedInOnePass) {
  std::string text = replaced(example_text(), kEnabled, "    enabled: maybe");
  text = replaced(text, kHuber, "    huber_scale: -1");
  const auto f = parse_failure(text);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(test::problem_count(f->what), 2u) << f->what;
  EXPECT_PROBLEM(f, line_with(text, "enabled: maybe"), "estimation.refinement.enabled");
  EXPECT_PROBLEM(f, line_with(text, "huber_scale: -1"), "estimation.refinement.huber_scale");
}

TEST(TaskRefinement, TheTiltsAreReadAndReachTheOptions) {
  std::string text = replaced(example_text(), kGraspTilt, "    grasp_tilt: true");
  text = replaced(text, kEnvironmentTilt, "    environment_tilt: true");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  const RefinementOptions o = refinement_options(c);
  EXPECT_TRUE(o.grasp_tilt);
  EXPECT_TRUE(o.environment_tilt);
  EXPECT_EQ(o.tilt_pivot[0], "hole_center_x");
  EXPECT_EQ(o.tilt_pivot[2], "surface_height");
  // Off in the example.
  const RefinementOptions rigid = refinement_options(parse_task_config(example_text(), "x.yaml"));
  EXPECT_FALSE(rigid.grasp_tilt || rigid.environment_tilt);
}

TEST(TaskRefinement, ExactConditionsAreReadAndReachTheOptions) {
  const TaskConfig on =
      parse_task_config(replaced(example_text(), kExact, "    exact_conditions: true"), "x.yaml");
  EXPECT_TRUE(refinement_options(on).exact_conditions);
  EXPECT_FALSE(refinement_options(parse_task_config(example_text(), "x.yaml")).exact_conditions);
  EXPECT_FALSE(parse_task_config(without_refinement_block(), "x.yaml")
                   .estimation.refinement.exact_conditions);
}

TEST(TaskRefinement, ExactConditionsAreNotCombinedWithTheTilts) {
  std::string text = replaced(example_text(), kExact, "    exact_conditions: true");
  text = replaced(text, kGraspTilt, "    grasp_tilt: true");
  const auto f = parse_failure(text);
  ASSERT_TRUE(f.has_value());
  EXPECT_PROBLEM(f, line_with(text, "exact_conditions: true"),
                 "estimation.refinement.exact_conditions: cannot be combined with grasp_tilt or "
                 "environment_tilt in this version");
}

TEST(TaskRefinement, AnEnvironmentTiltNeedsItsPivot) {
  std::string text = replaced(example_text(), kEnvironmentTilt, "    environment_tilt: true");
  text =
      replaced(text, std::string(kPivot) + "  # the point the environment tilt turns about\n", "");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "environment_tilt: true"),
                 "estimation.refinement.environment_tilt: needs tilt_pivot");
}

TEST(TaskRefinement, ATiltSearchNeedsTheEnvironmentTilt) {
  const std::string text = replaced(example_text(), kSearch, "    tilt_search_deg: 3");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "tilt_search_deg: 3"),
                 "estimation.refinement.tilt_search_deg: searches a start for the tilts the "
                 "refinement estimates, and none is: set environment_tilt or grasp_tilt: true");
}

TEST(TaskRefinement, ATiltSearchGridOfHoursIsRefused) {
  // +-10 deg at 0.5: 41 x 41 pipeline runs.
  std::string text = replaced(example_text(), kEnvironmentTilt, "    environment_tilt: true");
  text = replaced(text, kSearch, "    tilt_search_deg: 10");
  text = replaced(text, kSearchStep, "    tilt_search_step_deg: 0.5");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "tilt_search_deg: 10"),
                 "estimation.refinement.tilt_search_deg: the search grid would be 41 x 41 cells");
  // +-10 at 1: 21 across, the most allowed.
  text = replaced(text, "    tilt_search_step_deg: 0.5", "    tilt_search_step_deg: 1");
  EXPECT_TRUE(tilt_search_options(parse_task_config(text, "x.yaml")));
}

TEST(TaskRefinement, TheTiltSearchReachesItsOptionsInRadians) {
  std::string text = replaced(example_text(), kEnvironmentTilt, "    environment_tilt: true");
  EXPECT_FALSE(tilt_search_options(parse_task_config(text, "x.yaml")));  // 0: no search
  text = replaced(text, kSearch, "    tilt_search_deg: 3");
  text = replaced(text, kSearchStep, "    tilt_search_step_deg: 0.5");
  const auto o = tilt_search_options(parse_task_config(text, "x.yaml"));
  ASSERT_TRUE(o);
  EXPECT_DOUBLE_EQ(o->range, 3.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(o->step, 0.5 * std::numbers::pi / 180.0);
  EXPECT_EQ(o->halvings, 2);
  EXPECT_TRUE(o->environment);
  EXPECT_FALSE(o->grasp);
}

TEST(TaskRefinementOptions, AreMadeFromTheTask) {
  std::string text = replaced(example_text(), kHuber, "    huber_scale: 1.5");
  text = replaced(text, kIterations, "    max_iterations: 7");
  text = replaced(text, "max_std: 1.0", "max_std: 0.25");
  const RefinementOptions o = refinement_options(parse_task_config(text, "x.yaml"));
  EXPECT_EQ(o.huber_scale, 1.5);
  EXPECT_EQ(o.max_iterations, 7);
  EXPECT_EQ(o.max_std, 0.25);
  EXPECT_EQ(o.point_label, "rim");
  EXPECT_EQ(o.circle_center_x, "hole_center_x");
  EXPECT_EQ(o.circle_center_y, "hole_center_y");
  EXPECT_EQ(o.circle_radius, "hole_radius");
  // Bounds as the parameters declare them; none for a parameter without.
  ASSERT_EQ(o.bounds.count("peg_length"), 1u);
  EXPECT_EQ(o.bounds.at("peg_length"), std::make_pair(0.0, 1.0));
  EXPECT_EQ(o.bounds.at("hole_radius"), std::make_pair(0.0, 0.1));
  EXPECT_EQ(o.bounds.count("surface_height"), 0u);
  // The same bounds the two-pass estimate is held to.
  EXPECT_EQ(o.bounds, estimation_options(parse_task_config(text, "x.yaml")).bounds);
}

TEST(TaskRefinementOptions, AnOpenBoundIsInfinite) {
  const std::string text =
      replaced(example_text(), "peg_length:     {min: 0.0, max: 1.0}", "peg_length: {min: 0.0}");
  const RefinementOptions o = refinement_options(parse_task_config(text, "x.yaml"));
  EXPECT_EQ(o.bounds.at("peg_length").first, 0.0);
  EXPECT_EQ(o.bounds.at("peg_length").second, std::numeric_limits<double>::infinity());
}

TEST(TaskRefinementOptions, WithoutACircleFitNoCircleIsNamed) {
  std::string text = example_text();
  const std::size_t from = text.find("  circle_fit:");
  const std::size_t to = text.find("  refinement:");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  text.erase(from, to - from);
  const RefinementOptions o = refinement_options(parse_task_config(text, "x.yaml"));
  EXPECT_TRUE(o.circle_center_x.empty());
  EXPECT_TRUE(o.circle_center_y.empty());
  EXPECT_TRUE(o.circle_radius.empty());
}

}  // namespace
}  // namespace contactid
