// Consistency of the network: names used are defined, every state can be
// reached, nothing is reported twice, and all problems come at once.
#include <gtest/gtest.h>

#include "task_test_util.hpp"

namespace contactid {
namespace {

using test::example_text;
using test::line_with;
using test::parse_failure;
using test::replaced;

TEST(TaskNetwork, StateNamingAnUnknownContact) {
  const std::string text = replaced(example_text(), "  c23: [c2, c3]", "  c23: [c2, c4]");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  c23: [c2, c4]"),
                 "states.c23[1]: unknown contact 'c4'; defined: c1, c2, c3");
  EXPECT_EQ(test::problem_count(f->what), 1u) << f->what;
}

TEST(TaskNetwork, TransitionFromAnUnknownState) {
  const std::string text =
      replaced(example_text(), "  c23: [free, c2]", "  c23: [free, c2]\n  c32: [free]");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  c32: [free]"),
                 "transitions.c32: unknown state 'c32'; defined: free, c1, c2, c3, c23");
}

TEST(TaskNetwork, TransitionToAnUnknownState) {
  const std::string text = replaced(example_text(), "  c1: [free, c2]", "  c1: [free, c2, c4]");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  c1: [free, c2, c4]"),
                 "transitions.c1[2]: unknown state 'c4'");
}

TEST(TaskNetwork, UnknownInitialAndDefaultStates) {
  std::string text = replaced(example_text(), "initial_state: free", "initial_state: start");
  text = replaced(text, "default_state: free", "default_state: idle");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "initial_state: start"),
                 "initial_state: unknown state 'start'; defined: free, c1");
  EXPECT_PROBLEM(f, line_with(text, "default_state: idle"), "default_state: unknown state 'idle'");
}

TEST(TaskNetwork, UnreachableStatesAreNamed) {
  const std::string text = replaced(example_text(), "  c1: [free, c2]", "  c1: [free]");
  const auto f = parse_failure(text);
  for (const char* state : {"c2", "c3", "c23"}) {
    const std::string entry = std::string("  ") + state + ": [";
    EXPECT_PROBLEM(f, line_with(text, entry),
                   std::string("states.") + state + ": state '" + state +
                       "' is not reachable from initial_state 'free' through the transitions");
  }
  EXPECT_EQ(test::problem_count(f->what), 3u) << f->what;
}

TEST(TaskNetwork, StatesWithTheSameContacts) {
  std::string text =
      replaced(example_text(), "  c23: [c2, c3]", "  c23: [c2, c3]\n  c32: [c3, c2]");
  text = replaced(text, "  c23: [free, c2]", "  c23: [free, c2, c3, c32]\n  c32: [free]");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  c32: [c3, c2]"),
                 "states.c32: has the same contacts as state 'c23' (line " +
                     std::to_string(line_with(text, "  c23: [c2, c3]")) + ")");
}

TEST(TaskNetwork, IncompatibleContacts) {
  std::string text = replaced(example_text(), "incompatible: []",
                              "incompatible:\n  - [c2, c3]\n  - [c1, c7]\n  - [c1]");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  c23: [c2, c3]"),
                 "states.c23: holds contacts 'c2' and 'c3', declared incompatible at line " +
                     std::to_string(line_with(text, "  - [c2, c3]")));
  EXPECT_PROBLEM(f, line_with(text, "  - [c1, c7]"),
                 "incompatible[1]: unknown contact 'c7'; defined: c1, c2, c3");
  EXPECT_PROBLEM(f, line_with(text, "  - [c1]"),
                 "incompatible[2]: expected a pair of contact names, got 1 names");
}

TEST(TaskNetwork, ContactPluginsMustBeListed) {
  const std::string text = replaced(example_text(), ", slide_along_axis]", "]");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  c3: {model"),
                 "contacts.c3.motion: plugin 'slide_along_axis' is not listed under plugins: "
                 "(line " +
                     std::to_string(line_with(text, "plugins:")) + ")");
}

TEST(TaskNetwork, UnusedContactAndPluginAreWarnings) {
  std::string text = replaced(example_text(), "  c3: {model",
                              "  c4: {model: c1_tangent, motion: fixed_in_object}\n  c3: {model");
  text = replaced(text, ", slide_along_axis]", ", slide_along_axis, rim_on_rim]");
  const TaskConfig c = parse_task_config(text, test::kSource);
  ASSERT_EQ(c.warnings.size(), 2u);
  const std::string plugins_line = std::to_string(line_with(text, "plugins:"));
  const std::string c4_line = std::to_string(line_with(text, "  c4: {model"));
  // Sorted by line: the plugins list comes first.
  EXPECT_EQ(c.warnings[0], std::string(test::kSource) + ":" + plugins_line +
                               ": plugins[6]: plugin 'rim_on_rim' is used by no contact");
  EXPECT_EQ(c.warnings[1], std::string(test::kSource) + ":" + c4_line +
                               ": contacts.c4: contact 'c4' is used by no state");
}

TEST(TaskNetwork, TerminalStateIsAWarning) {
  const std::string text = replaced(example_text(), "  c23: [free, c2]\n", "");
  const TaskConfig c = parse_task_config(text, test::kSource);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_TRUE(test::has_problem(c.warnings[0], test::kSource, line_with(text, "  c23: [c2, c3]"),
                                "states.c23: no transitions out of state 'c23'"))
      << c.warnings[0];
}

TEST(TaskNetwork, MissingTransitionsDoesNotMakeEveryStateUnreachable) {
  const std::string text =
      example_text().substr(0, example_text().find("transitions:")) + "incompatible: []\n";
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "task:"),
                 "transitions: required section 'transitions' is missing");
  EXPECT_EQ(test::problem_count(f->what), 1u) << f->what;
}

TEST(TaskNetwork, BrokenTransitionDoesNotMakeStatesUnreachable) {
  const std::string text = replaced(example_text(), "  free: [c1]", "  free: [c1, {x: 1}]");
  const auto f = parse_failure(text);
  EXPECT_PROBLEM(f, line_with(text, "  free: [c1, {x"),
                 "transitions.free[1]: expected a name, got a mapping");
  EXPECT_EQ(test::problem_count(f->what), 1u) << f->what;
}

TEST(TaskNetwork, SeveralErrorsInOneFileAreAllReported) {
  const std::string path = test::data_path("several_errors.yaml");
  const std::string text = test::read_file(path);
  try {
    load_task_config(path);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    auto at = [&](std::string_view needle) { return line_with(text, needle); };
    const std::vector<std::pair<std::size_t, std::string>> expected = {
        {at("peg_radius:"), "parameters.peg_radius: min (0.2) is greater than max (0.1)"},
        {at("motoin"), "contacts.c2.motoin: unknown key 'motoin'; did you mean 'motion'?"},
        {at("motoin"), "contacts.c2: missing 'motion'"},
        {at("  c2: {model"), "contacts.c2: contact 'c2' is used by no state"},
        {at("  c1: [c1, c9]"), "states.c1[1]: unknown contact 'c9'; defined: c1, c2"},
        {at("nowhere"), "transitions.free[1]: unknown state 'nowhere'"},
        {at("initial_state"), "initial_state: unknown state 'start'"},
        {at("window: abc"), "segmentation.window: expected an integer, got 'abc'"},
        {at("r2_threshold"), "segmentation.r2_threshold: must be in (0, 1] (got 2)"}};
    for (const auto& [line, reason] : expected) {
      if (reason.find("used by no state") != std::string::npos) {
        // A warning; it must not be mixed into the errors.
        EXPECT_EQ(what.find(reason), std::string::npos) << what;
        continue;
      }
      EXPECT_TRUE(test::has_problem(what, path, line, reason))
          << "line " << line << ": " << reason << "\nin:\n"
          << what;
    }
    EXPECT_EQ(test::problem_count(what), 8u) << what;
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), at("peg_radius:"));  // the first problem's
    // In file order.
    EXPECT_LT(what.find("min (0.2)"), what.find("motoin"));
    EXPECT_LT(what.find("motoin"), what.find("r2_threshold"));
  }
}

}  // namespace
}  // namespace contactid
