// check_task_plugins against a fake registry: unknown names, wrong kinds and
// undeclared parameters, all reported at once with the contact's line.
#include <gtest/gtest.h>

#include <map>

#include "task_test_util.hpp"

namespace contactid {
namespace {

using test::example_text;
using test::line_with;
using test::replaced;

class FakeRegistry {
 public:
  FakeRegistry() {
    const auto contact = PluginKind::contact_model;
    const auto motion = PluginKind::motion_constraint;
    facts_["c1_tangent"] = {
        contact, {"surface_height", "peg_radius", "peg_length"}, {}, {"peg_radius", "peg_length"}};
    facts_["c2_tangent"] = {contact,
                            {"peg_radius", "surface_height"},
                            {},
                            {"peg_radius", "surface_height", "hole_center_x", "hole_centre_y"}};
    facts_["c3_tangent"] = {contact, {"peg_radius", "peg_length"}, {"hole_radius"}, {}};
    facts_["fixed_in_object"] = {motion, {}, {}, {}};
    facts_["pivot_on_edge"] = {motion, {}, {}, {}};
    facts_["slide_along_axis"] = {motion, {}, {}, {}};
  }

  void remove(const std::string& name) { facts_.erase(name); }
  void add(const std::string& name, PluginFacts facts) { facts_[name] = std::move(facts); }

  std::optional<PluginFacts> operator()(const std::string& name) const {
    const auto it = facts_.find(name);
    if (it == facts_.end()) return std::nullopt;
    return it->second;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [name, facts] : facts_) out.push_back(name);
    return out;
  }

 private:
  std::map<std::string, PluginFacts> facts_;
};

/// what() of the ConfigError check_task_plugins throws ("" when it does not).
std::string check_failure(const TaskConfig& config, const FakeRegistry& registry,
                          std::vector<std::string> known) {
  try {
    check_task_plugins(config, registry, known);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), config.source);
    return e.what();
  }
  return "";
}

std::string check_failure(const TaskConfig& config, const FakeRegistry& registry) {
  return check_failure(config, registry, registry.names());
}

TEST(TaskPlugins, ExamplePassesWithAllPluginsKnown) {
  const TaskConfig config = load_task_config(test::example_path());
  EXPECT_NO_THROW(check_task_plugins(config, FakeRegistry(), FakeRegistry().names()));
}

TEST(TaskPlugins, UnknownModelListsTheKnownPlugins) {
  const std::string text = example_text();
  const TaskConfig config = parse_task_config(text, test::kSource);
  FakeRegistry registry;
  registry.remove("c2_tangent");
  const std::string what = check_failure(config, registry);
  EXPECT_TRUE(test::has_problem(
      what, test::kSource, line_with(text, "  c2: {model"),
      "contacts.c2.model: unknown plugin 'c2_tangent'; known: c1_tangent, c3_tangent, "
      "fixed_in_object, pivot_on_edge, slide_along_axis"))
      << what;
  EXPECT_EQ(test::problem_count(what), 1u) << what;  // not again for plugins[1]
}

TEST(TaskPlugins, UnknownMotionWithNoPluginsKnown) {
  const std::string text = example_text();
  const TaskConfig config = parse_task_config(text, test::kSource);
  FakeRegistry registry;
  registry.remove("slide_along_axis");
  const std::string what = check_failure(config, registry, {});
  EXPECT_TRUE(test::has_problem(what, test::kSource, line_with(text, "  c3: {model"),
                                "contacts.c3.motion: unknown plugin 'slide_along_axis'; known: "
                                "(none)"))
      << what;
}

TEST(TaskPlugins, UnknownListedPluginThatNoContactUses) {
  const std::string text =
      replaced(example_text(), ", slide_along_axis]", ", slide_along_axis, rim_on_rim]");
  const TaskConfig config = parse_task_config(text, test::kSource);
  const std::string what = check_failure(config, FakeRegistry());
  EXPECT_TRUE(test::has_problem(what, test::kSource, line_with(text, "plugins:"),
                                "plugins[6]: unknown plugin 'rim_on_rim'; known: c1_tangent"))
      << what;
}

TEST(TaskPlugins, ModelThatIsAMotionConstraintAndViceVersa) {
  const std::string text = replaced(example_text(), "{model: c2_tangent, motion: pivot_on_edge}",
                                    "{model: pivot_on_edge, motion: c2_tangent}");
  const TaskConfig config = parse_task_config(text, test::kSource);
  const std::string what = check_failure(config, FakeRegistry());
  const std::size_t line = line_with(text, "  c2: {model");
  EXPECT_TRUE(test::has_problem(what, test::kSource, line,
                                "contacts.c2.model: plugin 'pivot_on_edge' is a motion "
                                "constraint, but model needs a contact model"))
      << what;
  EXPECT_TRUE(test::has_problem(what, test::kSource, line,
                                "contacts.c2.motion: plugin 'c2_tangent' is a contact model, but "
                                "motion needs a motion constraint"))
      << what;
  EXPECT_EQ(test::problem_count(what), 2u) << what;
}

TEST(TaskPlugins, MissingParametersAndDerivedQuantities) {
  std::string text = replaced(example_text(), "  peg_length:     {min: 0.0, max: 1.0}\n", "");
  text = replaced(text, "  hole_radius:    {min: 0.0, max: 0.1}\n", "");
  text = text.substr(0, text.find("  circle_fit:"));  // it names hole_radius too
  const TaskConfig config = parse_task_config(text, test::kSource);
  const std::string what = check_failure(config, FakeRegistry());
  EXPECT_TRUE(test::has_problem(what, test::kSource, line_with(text, "  c1: {model"),
                                "contacts.c1.model: missing parameters: peg_length (plugin "
                                "'c1_tangent' estimates them; declare them under parameters:)"))
      << what;
  EXPECT_TRUE(test::has_problem(what, test::kSource, line_with(text, "  c3: {model"),
                                "contacts.c3.model: missing parameters: peg_length, hole_radius"))
      << what;
  EXPECT_EQ(test::problem_count(what), 2u) << what;
}

TEST(TaskPlugins, WithExactConditionsWhatTheyReadMustBeDeclared) {
  // The fake c2's exact condition reads a misspelt "hole_centre_y".
  const std::string off = example_text();
  EXPECT_EQ(check_failure(parse_task_config(off, test::kSource), FakeRegistry()), "");
  const std::string text =
      replaced(off, "    exact_conditions: false ", "    exact_conditions: true ");
  const std::string what = check_failure(parse_task_config(text, test::kSource), FakeRegistry());
  EXPECT_TRUE(test::has_problem(
      what, test::kSource, line_with(text, "  c2: {model"),
      "contacts.c2.model: missing parameters: hole_centre_y (the exact condition of plugin "
      "'c2_tangent' reads them, and estimation.refinement.exact_conditions is on; declare them "
      "under parameters:)"))
      << what;
  EXPECT_EQ(test::problem_count(what), 1u) << what;
}

TEST(TaskPlugins, AllProblemsAtOnceInLineOrder) {
  std::string text = replaced(example_text(), "  peg_radius: ", "  pin_radius: ");
  text = replaced(text, "{model: c3_tangent, motion: slide_along_axis}",
                  "{model: c3_tangent, motion: c3_tangent}");
  const TaskConfig config = parse_task_config(text, test::kSource);
  FakeRegistry registry;
  registry.remove("c1_tangent");
  const std::string what = check_failure(config, registry);
  EXPECT_EQ(test::problem_count(what), 4u) << what;
  EXPECT_TRUE(test::has_problem(what, test::kSource, line_with(text, "  c1: {model"),
                                "unknown plugin 'c1_tangent'"));
  EXPECT_TRUE(test::has_problem(what, test::kSource, line_with(text, "  c2: {model"),
                                "missing parameters: peg_radius"));
  EXPECT_TRUE(test::has_problem(what, test::kSource, line_with(text, "  c3: {model"),
                                "missing parameters: peg_radius"));
  EXPECT_TRUE(test::has_problem(what, test::kSource, line_with(text, "  c3: {model"),
                                "plugin 'c3_tangent' is a contact model, but motion needs"));
  // c1_tangent is reported at the contact that uses it, not again in plugins:.
  EXPECT_EQ(what.find("plugins[0]"), std::string::npos) << what;
  EXPECT_LT(what.find("unknown plugin 'c1_tangent'"), what.find("is a contact model"));
}

TEST(TaskPlugins, HandBuiltConfigWithoutLines) {
  TaskConfig config;
  config.source = "built-in";
  config.contacts.push_back(ContactSpec{"c1", "c1_tangent", "fixed_in_object", 0});
  const std::string what = check_failure(config, FakeRegistry());
  EXPECT_EQ(what,
            "built-in: contacts.c1.model: missing parameters: surface_height, peg_radius, "
            "peg_length (plugin 'c1_tangent' estimates them; declare them under parameters:)");
}

}  // namespace
}  // namespace contactid
