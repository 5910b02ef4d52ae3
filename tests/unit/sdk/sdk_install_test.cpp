// What the tutorial of docs/writing-a-plugin.md produced (the fixture test
// SdkTutorial.StepsRunLiterally runs it first): the installed package, the
// outside plugin built against it, and the installed estimator using it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kPrefix = SDK_PREFIX;
const fs::path kProject = SDK_PROJECT_DIR;
const fs::path kExample = fs::path(CONTACTID_SOURCE_DIR) / "examples" / "custom_plugin";

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct RunResult {
  int code;
  std::string out;
};

// Runs `command` with a clean library and plugin environment, as a user's
// shell would: nothing but the install's own RPATH and layout may help.
RunResult run(const std::string& command) {
  const fs::path log = fs::path(testing::TempDir()) /
                       (std::string("sdk_") +
                        testing::UnitTest::GetInstance()->current_test_info()->name() + ".log");
  const std::string full =
      "env -u LD_LIBRARY_PATH -u CONTACTID_PLUGIN_PATH " + command + " > " + log.string() + " 2>&1";
  const int status = std::system(full.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log)};
}

TEST(SdkTutorial, WritesExactlyTheExampleProjectsFiles) {
  // The page quotes examples/custom_plugin, all of it, byte for byte.
  std::vector<std::string> example_files;
  for (const auto& entry : fs::directory_iterator(kExample))
    example_files.push_back(entry.path().filename().string());
  EXPECT_EQ(example_files.size(), 3u);
  for (const std::string& name : example_files) {
    ASSERT_TRUE(fs::exists(kProject / name)) << name << " is in the example, not in the page";
    EXPECT_EQ(read_text(kProject / name), read_text(kExample / name)) << name;
  }
}

TEST(SdkInstall, HasHeadersLibrariesPackageAndPlugins) {
  for (const char* file :
       {"include/contactid/plugin_api.hpp", "include/contactid/plugin_sdk.hpp",
        "include/contactid/registry.hpp", "include/contactid/pose.hpp",
        "lib/libcontactid_plugin_api.so", "lib/libcontactid_core.so",
        "lib/libcontactid_registry.so", "lib/cmake/contactid/contactidConfig.cmake",
        "lib/cmake/contactid/contactidConfigVersion.cmake",
        "lib/cmake/contactid/contactidTargets.cmake", "lib/cmake/contactid/ContactidPlugin.cmake",
        "bin/contactid-estimate", "bin/contactid-simulate", "bin/contactid-cylinder-sim"})
    EXPECT_TRUE(fs::is_regular_file(kPrefix / file)) << file;
  // Every plugin of the build tree is installed, nothing else of it.
  const fs::path built = fs::path(CONTACTID_BINARY_DIR) / "lib" / "contactid" / "plugins";
  for (const auto& entry : fs::directory_iterator(built))
    EXPECT_TRUE(fs::exists(kPrefix / "lib/contactid/plugins" / entry.path().filename()))
        << entry.path().filename();
  // The exported targets carry the documented names.
  const std::string targets = read_text(kPrefix / "lib/cmake/contactid/contactidTargets.cmake");
  for (const char* target : {"contactid::plugin_api", "contactid::core", "contactid::registry"})
    EXPECT_NE(targets.find(std::string("add_library(") + target), std::string::npos) << target;
}

TEST(SdkInstall, PackageReportsTheHeadersAbiVersion) {
  const std::string header = read_text(SDK_PLUGIN_API_VERSION_HEADER);
  const std::string key = "kPluginAbiVersion = ";
  const std::size_t at = header.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::string version =
      header.substr(at + key.size(), header.find(';', at) - at - key.size());
  const std::string config = read_text(kPrefix / "lib/cmake/contactid/contactidConfig.cmake");
  EXPECT_NE(config.find("set(contactid_PLUGIN_ABI_VERSION " + version + ")"), std::string::npos)
      << config;
}

TEST(SdkInstall, AppsRunWithoutLibraryPathAndUseTheInstalledLibraries) {
  for (const char* app : {"contactid-estimate --version", "contactid-simulate --version",
                          "contactid-cylinder-sim --help"}) {
    const RunResult r = run((kPrefix / "bin").string() + "/" + app);
    EXPECT_EQ(r.code, 0) << app << "\n" << r.out;
  }
  // ldd resolves contactid's libraries inside the prefix, not in the build tree.
  const RunResult r = run("ldd " + (kPrefix / "bin/contactid-estimate").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* lib : {"libcontactid_core.so", "libcontactid_registry.so"}) {
    const std::size_t line = r.out.find(lib);
    ASSERT_NE(line, std::string::npos) << r.out;
    const std::string entry = r.out.substr(line, r.out.find('\n', line) - line);
    EXPECT_NE(entry.find((kPrefix / "bin/../lib").string()), std::string::npos) << entry;
  }
}

TEST(SdkPlugin, ExportsOnlyItsEntryPoint) {
  const fs::path plugin = kPrefix / "lib/contactid/plugins/contactid_plugin_tip_rim_on_table.so";
  const RunResult r = run("nm -D --defined-only " + plugin.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream lines(r.out);
  std::vector<std::string> symbols;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) symbols.push_back(line.substr(line.rfind(' ') + 1));
  EXPECT_EQ(symbols, std::vector<std::string>{"contactid_plugin_entry"}) << r.out;
}

TEST(SdkPlugin, InstalledEstimatorFindsItInItsOwnPluginFolder) {
  const RunResult r = run((kPrefix / "bin/contactid-estimate").string() + " --list-plugins");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string installed =
      (kPrefix / "lib/contactid/plugins/contactid_plugin_tip_rim_on_table.so").string();
  EXPECT_NE(r.out.find("tip_rim_on_table  [contact model]  " + installed), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("refused: (none)"), std::string::npos) << r.out;
}

TEST(SdkPlugin, EstimateWithItRecoversThePegWithinThreeStd) {
  // result.json of the tutorial's last step: the installed estimator, the
  // installed plugin, the tutorial's task and simulated log.
  std::ifstream result_file(kProject / "result.json"), truth_file(kProject / "truth.json");
  ASSERT_TRUE(result_file && truth_file);
  const json result = json::parse(result_file), truth = json::parse(truth_file);
  for (const char* name : {"peg_radius", "peg_length", "surface_height", "hole_center_x",
                           "hole_center_y", "hole_radius"}) {
    ASSERT_TRUE(result["parameters"].contains(name)) << name;
    const double value = result["parameters"][name]["value"].get<double>();
    const double std = result["parameters"][name]["std"].get<double>();
    const double expected = truth["parameters"][name].get<double>();
    EXPECT_LE(std::abs(value - expected), 3.0 * std) << name << " " << value << " +- " << std;
  }
  // State c1 is the plugin's: it was estimated from its rows, and supplied
  // the peg length.
  bool c1_identifiable = false;
  for (const auto& state : result["states"])
    if (state["state"] == "c1") c1_identifiable = state["first_pass"]["identifiable"].get<bool>();
  EXPECT_TRUE(c1_identifiable);
  EXPECT_EQ(result["two_pass_parameters"]["peg_length"]["source"], "c1");
  // The answer is the joint refinement's, which the plugin gets without more code.
  EXPECT_EQ(result["parameters"]["peg_length"]["source"], "refinement");
}

}  // namespace
