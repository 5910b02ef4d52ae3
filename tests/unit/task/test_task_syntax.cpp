// Problems of form: YAML syntax, unknown and duplicate keys, missing sections,
// values of the wrong type.
#include <gtest/gtest.h>

#include "task_test_util.hpp"

namespace contactid {
namespace {

using test::example_text;
using test::line_with;
using test::parse_failure;
using test::replaced;

TEST(TaskSyntax, YamlSyntaxErrorNamesFileAndLine) {
  const std::string path = test::data_path("syntax_error.yaml");
  try {
    load_task_config(path);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path);
    // yaml-cpp notices the unclosed flow list where the mapping resumes.
    EXPECT_GE(e.line(), 5u);
    EXPECT_EQ(what.rfind(path + ":" + std::to_string(e.line()) + ": YAML syntax error: ", 0), 0u)
        << what;
  }
}

TEST(TaskSyntax, UnknownTopLevelKeySuggestsTheClosest) {
  const std::string text = replaced(example_text(), "transitions:", "transitons:");
  const auto f = parse_failure(text);
  const std::size_t line = line_with(text, "transitons:");
  EXPECT_PROBLEM(f, line, "transitons: unknown key 'transitons'; did you mean 'transitions'?");
  EXPECT_PROBLEM(f, line, "allowed: task, description, plugins, parameters, contacts, states");
  // The misspelt section is not read, so the required one is missing too.
  // Reported where the document's mapping starts: its first key.
  EXPECT_PROBLEM(f, line_with(text, "task:"),
                 "transitions: required section 'transitions' is missing");
}

TEST(TaskSyntax, UnknownKeyInSegmentationSuggests) {
  const std::string text = replaced(example_text(), "  window: 30", "  widnow: 30");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "widnow"),
                 "segmentation.widnow: unknown key 'widnow'; did you mean 'window'?");
  EXPECT_PROBLEM(f, line_with(text, "widnow"),
                 "(allowed: method, window, window_seconds, window_stride, "
                 "window_stride_seconds, alignment, r2_threshold, "
                 "condition_limit, estimator, min_segment_samples, min_segment_seconds, "
                 "switch_penalty, switch_penalty_rate, outlier_scale, residual_cap, lift_off_cost, "
                 "boundaries, onset_reach_seconds, max_iterations, proposal_support_windows)");
  EXPECT_EQ(test::problem_count(f->what), 1u);
}

TEST(TaskSyntax, FarUnknownKeyGetsNoSuggestion) {
  const std::string text = replaced(example_text(), "  window: 30", "  colour: red");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "colour"),
                 "segmentation.colour: unknown key 'colour' (allowed:");
  EXPECT_EQ(f->what.find("did you mean"), std::string::npos) << f->what;
}

TEST(TaskSyntax, UnknownKeysAtEveryLevel) {
  std::string text = replaced(example_text(), "motion: pivot_on_edge", "motoin: pivot_on_edge");
  text =
      replaced(text, "peg_length:     {min: 0.0, max: 1.0}", "peg_length: {min: 0.0, maxi: 1.0}");
  text = replaced(text, "  max_std: 1.0", "  max_sd: 1.0");
  text = replaced(text, "    point_label: rim", "    label: rim");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "motoin"),
                 "contacts.c2.motoin: unknown key 'motoin'; did you mean 'motion'?");
  EXPECT_PROBLEM(f, line_with(text, "motoin"), "contacts.c2: missing 'motion'");
  EXPECT_PROBLEM(f, line_with(text, "maxi"),
                 "parameters.peg_length.maxi: unknown key 'maxi'; did you mean 'max'?");
  EXPECT_PROBLEM(f, line_with(text, "max_sd"),
                 "estimation.max_sd: unknown key 'max_sd'; did you mean 'max_std'?");
  EXPECT_PROBLEM(f, line_with(text, "    label: rim"),
                 "estimation.circle_fit.label: unknown key 'label'");
  EXPECT_PROBLEM(f, line_with(text, "  circle_fit:"),
                 "estimation.circle_fit: missing 'point_label'");
}

TEST(TaskSyntax, DuplicateKeysAreReportedWithBothLines) {
  std::string text = replaced(example_text(), "  c3: {model",
                              "  c1: {model: c2_tangent, motion: pivot_on_edge}\n  c3: {model");
  text = replaced(text, "  window: 30", "  window: 30\n  window: 40");
  const auto f = parse_failure(text);
  const std::size_t first_c1 = line_with(text, "  c1: {model");
  const std::size_t second_c1 = line_with(text, "  c1: {model: c2_tangent");
  EXPECT_PROBLEM(
      f, second_c1,
      "contacts.c1: duplicate key 'c1' (first at line " + std::to_string(first_c1) + ")");
  EXPECT_PROBLEM(f, line_with(text, "  window: 40"), "segmentation.window: duplicate key 'window'");
}

TEST(TaskSyntax, MissingRequiredSectionsAreAllNamed) {
  const auto f = parse_failure("description: nothing else\n");
  for (const char* section : {"task", "contacts", "states", "transitions", "initial_state"})
    EXPECT_PROBLEM(f, 1u, std::string(section) + ": required section '" + section + "' is missing");
  EXPECT_EQ(test::problem_count(f->what), 5u);
}

TEST(TaskSyntax, EmptyFileMissesEverySection) {
  const auto f = parse_failure("");
  EXPECT_PROBLEM(f, 0u, "task: required section 'task' is missing");
  EXPECT_EQ(test::problem_count(f->what), 5u);
  EXPECT_EQ(f->file, test::kSource);
}

TEST(TaskSyntax, DocumentMustBeAMapping) {
  const auto f = parse_failure("- task\n- states\n");
  EXPECT_PROBLEM(f, 1u, "a task configuration is a mapping of sections");
}

TEST(TaskSyntax, OneDocumentOnly) {
  const auto f = parse_failure(example_text() + "---\ntask: other\n");
  // The second document is reported where it starts, at its '---'.
  EXPECT_PROBLEM(f, line_with(example_text() + "---\n", "---"),
                 "one YAML document, found more than one");
}

TEST(TaskSyntax, WrongTypesOfNamesAndLists) {
  std::string text = replaced(example_text(), "task: peg_in_hole", "task: [peg, hole]");
  text = replaced(text, "  c3: [c3]", "  c3: c3");
  text = replaced(text, "  c2: {model: c2_tangent, motion: pivot_on_edge}", "  c2: c2_tangent");
  text = replaced(text, "  free: [c1]", "  free: [c1 and more]");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "task: [peg"), "task: expected a name, got a list");
  EXPECT_PROBLEM(f, line_with(text, "  c3: c3"), "states.c3: expected a list of names, got 'c3'");
  EXPECT_PROBLEM(f, line_with(text, "  c2: c2_tangent"),
                 "contacts.c2: expected {model: PLUGIN, motion: PLUGIN}");
  EXPECT_PROBLEM(f, line_with(text, "c1 and more"),
                 "transitions.free[0]: invalid name 'c1 and more'");
  // The broken contact and state are still defined: no "unknown" consequences.
  EXPECT_EQ(f->what.find("unknown"), std::string::npos) << f->what;
  EXPECT_EQ(test::problem_count(f->what), 4u) << f->what;
}

TEST(TaskSyntax, RepeatedListItems) {
  std::string text = replaced(example_text(), "  c23: [c2, c3]", "  c23: [c2, c3, c2]");
  text = replaced(text, "plugins: [c1_tangent,", "plugins: [c1_tangent, c1_tangent,");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  c23: [c2"), "states.c23[2]: 'c2' is listed twice");
  EXPECT_PROBLEM(f, line_with(text, "plugins:"), "plugins[1]: 'c1_tangent' is listed twice");
}

}  // namespace
}  // namespace contactid

namespace contactid {
namespace {

// yaml-cpp 0.7's LoadAll never returns on a lone ',' (yaml-cpp#1040); the
// loader must come back with an error instead (found by fuzz_task_config).
TEST(TaskSyntax, MalformedYamlThatHangsLoadAllIsAnError) {
  // The message names the file and the line of the problem.
  const auto expect_error = [](const std::string& text, const std::string& file,
                               const std::string& located) {
    try {
      parse_task_config(text, file);
      ADD_FAILURE() << "no ConfigError for " << file;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), file) << e.what();
      EXPECT_EQ(e.line(), 1u) << e.what();
      EXPECT_NE(std::string(e.what()).find(located), std::string::npos) << e.what();
    }
  };
  expect_error(",", "comma.yaml",
               "comma.yaml:1: a task file holds one YAML document, found more than one");
  expect_error("task: a\n---\ntask: b\n", "two.yaml",
               "two.yaml:2: a task file holds one YAML document, found more than one");
}

}  // namespace
}  // namespace contactid
