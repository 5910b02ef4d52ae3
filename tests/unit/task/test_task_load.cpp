// The example task file loads with the values it states, and omitted optional
// sections take their documented defaults.
#include <gtest/gtest.h>

#include "task_test_util.hpp"

namespace contactid {
namespace {

using test::example_text;
using test::line_with;
using test::replaced;

TEST(TaskLoad, ExampleFileHasTheStatedValues) {
  const TaskConfig c = load_task_config(test::example_path());
  const std::string text = example_text();
  EXPECT_EQ(c.source, test::example_path());
  EXPECT_EQ(c.task, "peg_in_hole");
  EXPECT_EQ(c.description, "3-D peg-in-hole insertion (Debus, Dupont & Howe)");
  EXPECT_EQ(c.plugins,
            (std::vector<std::string>{"c1_tangent", "c2_tangent", "c3_tangent", "fixed_in_object",
                                      "pivot_on_edge", "slide_along_axis"}));

  ASSERT_EQ(c.parameters.size(), 6u);
  const std::vector<std::string> names = {"peg_radius",    "peg_length",    "surface_height",
                                          "hole_center_x", "hole_center_y", "hole_radius"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(c.parameters[i].name, names[i]);
  EXPECT_EQ(c.find_parameter("peg_radius")->min, 0.0);
  EXPECT_EQ(c.find_parameter("peg_radius")->max, 0.1);
  EXPECT_EQ(c.find_parameter("peg_length")->max, 1.0);
  EXPECT_FALSE(c.find_parameter("surface_height")->min.has_value());
  EXPECT_FALSE(c.find_parameter("hole_center_x")->max.has_value());
  EXPECT_EQ(c.find_parameter("hole_radius")->max, 0.1);
  EXPECT_EQ(c.find_parameter("hole_radius")->line, line_with(text, "  hole_radius:"));

  ASSERT_EQ(c.contacts.size(), 3u);
  const ContactSpec* c2 = c.find_contact("c2");
  ASSERT_NE(c2, nullptr);
  EXPECT_EQ(c2->model, "c2_tangent");
  EXPECT_EQ(c2->motion, "pivot_on_edge");
  EXPECT_EQ(c2->line, line_with(text, "  c2: {model"));
  EXPECT_EQ(c.find_contact("c1")->motion, "fixed_in_object");
  EXPECT_EQ(c.find_contact("c3")->model, "c3_tangent");
  EXPECT_EQ(c.find_contact("c3")->motion, "slide_along_axis");

  ASSERT_EQ(c.states.size(), 5u);
  EXPECT_TRUE(c.find_state("free")->contacts.empty());
  EXPECT_EQ(c.find_state("c23")->contacts, (std::vector<std::string>{"c2", "c3"}));
  EXPECT_EQ(c.find_state("c23")->line, line_with(text, "  c23: [c2, c3]"));
  EXPECT_EQ(c.initial_state, "free");
  EXPECT_EQ(c.default_state, "free");

  const std::map<std::string, std::vector<std::string>> transitions = {
      {"free", {"c1"}},
      {"c1", {"free", "c2"}},
      {"c2", {"free", "c1", "c3", "c23"}},
      {"c3", {"free", "c2", "c23"}},
      {"c23", {"free", "c2"}}};
  EXPECT_EQ(c.transitions, transitions);
  EXPECT_TRUE(c.incompatible.empty());

  EXPECT_EQ(c.segmentation.window, 30u);
  EXPECT_EQ(c.segmentation.alignment, WindowAlignment::centered);
  EXPECT_EQ(c.segmentation.r2_threshold, 0.99);
  EXPECT_EQ(c.segmentation.condition_limit, 1.0e4);
  EXPECT_EQ(c.segmentation.estimator, FitMethod::tls);
  EXPECT_EQ(c.segmentation.min_segment_samples, 10u);

  EXPECT_EQ(c.estimation.estimator, FitMethod::iv);
  EXPECT_EQ(c.estimation.rank_tolerance, 1.0e-9);
  EXPECT_EQ(c.estimation.max_std, 1.0);
  ASSERT_TRUE(c.estimation.circle_fit.has_value());
  EXPECT_EQ(c.estimation.circle_fit->point_label, "rim");
  EXPECT_EQ(c.estimation.circle_fit->center_x, "hole_center_x");
  EXPECT_EQ(c.estimation.circle_fit->center_y, "hole_center_y");
  EXPECT_EQ(c.estimation.circle_fit->radius, "hole_radius");
  EXPECT_EQ(c.estimation.circle_fit->line, line_with(text, "  circle_fit:"));

  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front();
}

TEST(TaskLoad, EveryNamedItemHasItsLine) {
  const TaskConfig c = load_task_config(test::example_path());
  const std::string text = example_text();
  EXPECT_EQ(c.line_of("task"), line_with(text, "task: peg_in_hole"));
  EXPECT_EQ(c.line_of("plugins"), line_with(text, "plugins: ["));
  EXPECT_EQ(c.line_of("plugins[5]"), line_with(text, "plugins: ["));
  EXPECT_EQ(c.line_of("contacts.c3.motion"), line_with(text, "  c3: {model"));
  EXPECT_EQ(c.line_of("transitions.c2"), line_with(text, "  c2: [free, c1, c3, c23]"));
  EXPECT_EQ(c.line_of("transitions.c2[3]"), line_with(text, "  c2: [free, c1, c3, c23]"));
  EXPECT_EQ(c.line_of("segmentation.window"), line_with(text, "  window: 30"));
  EXPECT_EQ(c.line_of("estimation.circle_fit.radius"), line_with(text, "    radius:"));
  EXPECT_EQ(c.line_of("no.such.key"), 0u);
}

TEST(TaskLoad, DefaultsApplyWhenSettingsAreOmitted) {
  const std::string text = example_text();
  const std::string without = text.substr(0, text.find("segmentation:"));
  const TaskConfig c = parse_task_config(without, "short.yaml");
  const SegmentationSettings s;
  EXPECT_EQ(s.window, 30u);
  EXPECT_EQ(s.alignment, WindowAlignment::centered);
  EXPECT_EQ(s.r2_threshold, 0.99);
  EXPECT_EQ(s.condition_limit, 1.0e4);
  EXPECT_EQ(s.estimator, FitMethod::tls);
  EXPECT_EQ(s.min_segment_samples, 10u);
  EXPECT_EQ(c.segmentation.window, s.window);
  EXPECT_EQ(c.segmentation.alignment, s.alignment);
  EXPECT_EQ(c.segmentation.r2_threshold, s.r2_threshold);
  EXPECT_EQ(c.segmentation.condition_limit, s.condition_limit);
  EXPECT_EQ(c.segmentation.estimator, s.estimator);
  EXPECT_EQ(c.segmentation.min_segment_samples, s.min_segment_samples);
  EXPECT_EQ(c.segmentation.boundaries, BoundaryRule::posterior_median);
  EXPECT_EQ(c.estimation.estimator, FitMethod::iv);
  EXPECT_EQ(c.estimation.rank_tolerance, 1.0e-9);
  EXPECT_EQ(c.estimation.max_std, 1.0);
  EXPECT_FALSE(c.estimation.circle_fit.has_value());
  EXPECT_EQ(c.source, "short.yaml");
}

TEST(TaskLoad, PartialSettingsKeepTheOtherDefaults) {
  std::string text = example_text();
  text = text.substr(0, text.find("segmentation:")) +
         "segmentation:\n  window: 50\n  alignment: trailing\n  estimator: ls\n"
         "  boundaries: most_likely\n"
         "estimation:\n  estimator: tls\n  circle_fit:\n";
  const TaskConfig c = parse_task_config(text, "partial.yaml");
  EXPECT_EQ(c.segmentation.window, 50u);
  EXPECT_EQ(c.segmentation.alignment, WindowAlignment::trailing);
  EXPECT_EQ(c.segmentation.estimator, FitMethod::ls);
  EXPECT_EQ(c.segmentation.boundaries, BoundaryRule::most_likely);
  EXPECT_EQ(c.segmentation.r2_threshold, 0.99);
  EXPECT_EQ(c.segmentation.min_segment_samples, 10u);
  EXPECT_EQ(c.estimation.estimator, FitMethod::tls);
  EXPECT_EQ(c.estimation.max_std, 1.0);
  EXPECT_FALSE(c.estimation.circle_fit.has_value());  // an empty circle_fit: means none
}

TEST(TaskLoad, DefaultStateFallsBackToInitialState) {
  const std::string text = replaced(replaced(example_text(), "default_state: free", ""),
                                    "initial_state: free", "initial_state: c1");
  // c1 as the start still reaches every state through the example transitions.
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(c.initial_state, "c1");
  EXPECT_EQ(c.default_state, "c1");
}

TEST(TaskLoad, PluginsComeFromTheContactsWhenNotListed) {
  const std::string text = replaced(example_text(), "plugins: [", "# plugins: [");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_EQ(c.plugins,
            (std::vector<std::string>{"c1_tangent", "fixed_in_object", "c2_tangent",
                                      "pivot_on_edge", "c3_tangent", "slide_along_axis"}));
}

TEST(TaskLoad, OptionalFormsAreAccepted) {
  std::string text = replaced(example_text(), "surface_height: {}", "surface_height:");
  text = replaced(text, "incompatible: []", "incompatible: [[c1, c3]]");
  text = replaced(text, "  free: []", "  free:");
  const TaskConfig c = parse_task_config(text, "x.yaml");
  EXPECT_FALSE(c.find_parameter("surface_height")->min.has_value());
  EXPECT_TRUE(c.find_state("free")->contacts.empty());
  ASSERT_EQ(c.incompatible.size(), 1u);
  EXPECT_EQ(c.incompatible[0].first, "c1");
  EXPECT_EQ(c.incompatible[0].second, "c3");
  EXPECT_EQ(c.incompatible[0].line, line_with(text, "incompatible:"));
}

TEST(TaskLoad, MissingFileNamesTheFile) {
  try {
    load_task_config("/nonexistent/dir/task.yaml");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/task.yaml");
    EXPECT_EQ(e.line(), 0u);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/task.yaml: cannot open"),
              std::string::npos)
        << e.what();
  }
}

TEST(TaskLoad, DirectoryIsNotATaskFile) {
  const std::string dir = test::data_path("");
  try {
    load_task_config(dir);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), dir);
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(TaskLoad, EnumsPrintAsInTheFile) {
  EXPECT_EQ(to_string(FitMethod::ls), "ls");
  EXPECT_EQ(to_string(FitMethod::tls), "tls");
  EXPECT_EQ(to_string(WindowAlignment::centered), "centered");
  EXPECT_EQ(to_string(WindowAlignment::trailing), "trailing");
  EXPECT_EQ(to_string(WindowAlignment::leading), "leading");
}

}  // namespace
}  // namespace contactid
