// Broken plugins (faulty_c1.cpp) in place of c1_tangent in the example task:
// contactid-estimate must name the plugin and the fault, exit with a
// documented code instead of crashing, and write no result.
#include <gtest/gtest.h>

#include <ostream>

#include "cli_run.hpp"
#include "contactid/registry.hpp"

namespace contactid::test {
namespace {

constexpr int kPluginErrorExit = 6;  // README: exit codes of contactid-estimate
constexpr int kConfigErrorExit = 4;

const fs::path kFaultyDir = FAULTY_PLUGIN_DIR;

// The example task with contact c1's model replaced by `plugin`.
fs::path task_using(const std::string& plugin, const fs::path& folder) {
  std::string text = read_text(kExampleDir / "task.yaml");
  for (const std::string from : {"plugins: [c1_tangent,", "c1: {model: c1_tangent,"}) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "the example task changed: " << from;
    if (at != std::string::npos)
      text.replace(at, from.size(), std::string(from).replace(from.find("c1_tangent"), 10, plugin));
  }
  const fs::path task = folder / "task.yaml";
  write_text(task, text);
  return task;
}

CommandRun estimate_with(const std::string& fault, const fs::path& folder) {
  return run_estimate("--task " + quoted(task_using("faulty_" + fault, folder)) + " --input " +
                          quoted(kExampleDir / "insertion.csv") + " --use-labels --plugins " +
                          quoted(kFaultyDir / fault) + " --output " +
                          quoted(folder / "RESULT.json"),
                      folder);
}

struct RunTimeFault {
  std::string fault;
  std::string message;  ///< must appear in the estimator's output
};

// The parameter as ctest lists it: the fault's name, not the struct's bytes.
void PrintTo(const RunTimeFault& c, std::ostream* out) { *out << c.fault; }

class FaultAtRunTime : public ::testing::TestWithParam<RunTimeFault> {};

// The plugin loads, and fails when the core asks it for a contact point.
TEST_P(FaultAtRunTime, IsAPluginErrorNamingThePlugin) {
  const fs::path folder = test_folder("faulty_plugins");
  const CommandRun run = estimate_with(GetParam().fault, folder);
  EXPECT_EQ(run.code, kPluginErrorExit) << run.output;
  EXPECT_NE(run.output.find("plugin error: plugin 'faulty_" + GetParam().fault +
                            "' (contact 'c1') at the pose of t = "),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find(GetParam().message), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(folder / "RESULT.json"));
}

INSTANTIATE_TEST_SUITE_P(
    Faults, FaultAtRunTime,
    ::testing::Values(
        RunTimeFault{"throws", "describe() threw: faulty plugin: describe() gives up"},
        RunTimeFault{"nan",
                     "describe() returned a non-finite value (NaN or infinity) in "
                     "env_parameters (B_w)"},
        RunTimeFault{"extra_column",
                     "describe() wrote past the end of object_parameters (B_g) "
                     "(more rows or columns than the descriptor's 3 parameters "
                     "and 2 coordinates)"},
        RunTimeFault{"extra_row", "describe() wrote past the end of coordinate_columns (G)"}),
    [](const auto& info) { return info.param.fault; });

// Only the poses after t = 1 s give NaN: the message names the first of them.
TEST(FaultyPlugin, NanIsReportedAtTheFirstBadPose) {
  const fs::path folder = test_folder("faulty_plugins");
  const CommandRun run = estimate_with("nan", folder);
  const std::size_t at = run.output.find("at the pose of t = ");
  ASSERT_NE(at, std::string::npos) << run.output;
  EXPECT_GT(std::stod(run.output.substr(at + 19)), 1.0) << run.output;
}

struct LoadFault {
  std::string fault;
  std::string refusal;  ///< must appear in the registry's reason
};

void PrintTo(const LoadFault& c, std::ostream* out) { *out << c.fault; }

class FaultAtLoad : public ::testing::TestWithParam<LoadFault> {};

// The registry refuses the file, saying why, and lists it as refused.
TEST_P(FaultAtLoad, TheRegistryRefusesItWithTheReason) {
  const fs::path dir = kFaultyDir / GetParam().fault;
  const Registry registry = Registry::with_search_path({dir});
  EXPECT_TRUE(registry.plugins().empty());
  ASSERT_EQ(registry.refused().size(), 1u);
  EXPECT_EQ(registry.refused()[0].path.filename(),
            "contactid_plugin_faulty_" + GetParam().fault + ".so");
  EXPECT_NE(registry.refused()[0].reason.find(GetParam().refusal), std::string::npos)
      << registry.refused()[0].reason;

  const fs::path folder = test_folder("faulty_plugins");
  const CommandRun list = run_estimate("--list-plugins --plugins " + quoted(dir), folder);
  EXPECT_EQ(list.code, 0) << list.output;
  EXPECT_NE(list.output.find(GetParam().refusal), std::string::npos) << list.output;
}

// A task that needs the refused plugin stops before any estimate with a
// plugin error that names it and says why the registry refused it.
TEST_P(FaultAtLoad, ATaskNeedingItStopsNamingThePlugin) {
  const fs::path folder = test_folder("faulty_plugins");
  const CommandRun run = estimate_with(GetParam().fault, folder);
  EXPECT_EQ(run.code, kPluginErrorExit) << run.output;
  EXPECT_NE(run.output.find("plugin 'faulty_" + GetParam().fault + "'"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find(GetParam().refusal), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(folder / "RESULT.json"));
}

INSTANTIATE_TEST_SUITE_P(
    Faults, FaultAtLoad,
    ::testing::Values(
        LoadFault{"missing_symbol", "undefined symbol: contactid_faulty_plugin_undefined_function"},
        LoadFault{"wrong_abi", "ABI mismatch: ABI version " +
                                   std::to_string(kPluginAbiVersion + 1) + ", this build expects " +
                                   std::to_string(kPluginAbiVersion)}),
    [](const auto& info) { return info.param.fault; });

}  // namespace
}  // namespace contactid::test
