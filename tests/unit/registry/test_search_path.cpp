// The search path: CONTACTID_PLUGIN_PATH parsing, the fixed order cli > env >
// executable folder, and "first found wins" across folders.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "registry_test_support.hpp"

namespace contactid {
namespace {

namespace fs = std::filesystem;
using test::EnvGuard;
using test::kBadDir;
using test::kDupDir;
using test::kGoodDir;
using test::plugin_file;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(PluginPathVariable, SplitsAtColonsAndDropsEmptyEntries) {
  EXPECT_THAT(split_plugin_path("/a:/b/c"), ElementsAre("/a", "/b/c"));
  EXPECT_THAT(split_plugin_path(":/a::/b:"), ElementsAre("/a", "/b"));
  EXPECT_THAT(split_plugin_path("rel/dir"), ElementsAre("rel/dir"));
  EXPECT_TRUE(split_plugin_path("").empty());
  EXPECT_TRUE(split_plugin_path(":::").empty());
}

TEST(PluginSearchPath, CliThenEnvironmentThenExecutableFolder) {
  EnvGuard env(kPluginPathVariable, "/tmp/cid_env1::/tmp/cid_env2/");
  EXPECT_THAT(plugin_search_path({"/tmp/cid_cli1", "/tmp/cid_cli2"}),
              ElementsAre("/tmp/cid_cli1", "/tmp/cid_cli2", "/tmp/cid_env1", "/tmp/cid_env2",
                          executable_plugin_dir()));
}

TEST(PluginSearchPath, WithoutTheVariableOnlyCliAndExecutableFolder) {
  EnvGuard env(kPluginPathVariable, std::nullopt);
  EXPECT_THAT(plugin_search_path({"/tmp/cid_cli"}),
              ElementsAre("/tmp/cid_cli", executable_plugin_dir()));
  EXPECT_THAT(plugin_search_path({}), ElementsAre(executable_plugin_dir()));
}

TEST(PluginSearchPath, ExecutableFolderIsTheBuildTreePluginFolder) {
  // The test binary lives in build/bin, like the apps, so "../lib/contactid/
  // plugins" from it must be the folder contactid_add_plugin writes to.
  EXPECT_EQ(executable_plugin_dir(), fs::path(CONTACTID_PLUGIN_DIR).lexically_normal());
}

TEST(PluginSearchPath, RelativeFoldersBecomeAbsoluteAndRepeatsAreDropped) {
  EnvGuard env(kPluginPathVariable, kGoodDir.string() + ":" + (kGoodDir / ".").string());
  const auto path = plugin_search_path({"some/relative", kGoodDir, kGoodDir / ".." / "good"});
  EXPECT_THAT(path,
              ElementsAre(fs::current_path() / "some/relative", kGoodDir, executable_plugin_dir()));
}

TEST(PluginSearchPath, RegistryScansTheVariablesFoldersInOrder) {
  EnvGuard env(kPluginPathVariable, kBadDir.string() + ":" + kGoodDir.string());
  const Registry registry;
  ASSERT_GE(registry.search_path().size(), 2u);
  EXPECT_EQ(registry.search_path()[0], kBadDir);
  EXPECT_EQ(registry.search_path()[1], kGoodDir);
  EXPECT_NE(registry.find("test_point_on_plane"), nullptr);
  EXPECT_NE(test::find_refused(registry, plugin_file(kBadDir, "wrong_abi")), nullptr);
}

// Both folders hold a test_point_on_plane; the copies differ in description.
constexpr const char* kDupDescription = "duplicate copy (registry test fixture)";

TEST(DuplicateNames, CliFolderBeatsEnvironmentAndTheLoserNamesBothFiles) {
  EnvGuard env(kPluginPathVariable, kDupDir.string());
  const Registry registry({kGoodDir});
  const PluginRecord* winner = registry.find("test_point_on_plane");
  ASSERT_NE(winner, nullptr);
  EXPECT_EQ(winner->path, plugin_file(kGoodDir, "test_point_on_plane"));
  EXPECT_NE(winner->description, kDupDescription);

  const RefusedPlugin* loser =
      test::find_refused(registry, plugin_file(kDupDir, "test_point_on_plane"));
  ASSERT_NE(loser, nullptr);
  EXPECT_THAT(loser->reason, HasSubstr("duplicate plugin name 'test_point_on_plane'"));
  EXPECT_THAT(loser->reason, HasSubstr("already loaded from " +
                                       plugin_file(kGoodDir, "test_point_on_plane").string()));
}

TEST(DuplicateNames, SwappingTheFoldersSwapsTheWinner) {
  EnvGuard env(kPluginPathVariable, kGoodDir.string());
  const Registry registry({kDupDir});
  const PluginRecord* winner = registry.find("test_point_on_plane");
  ASSERT_NE(winner, nullptr);
  EXPECT_EQ(winner->path, plugin_file(kDupDir, "test_point_on_plane"));
  EXPECT_EQ(winner->description, kDupDescription);
  EXPECT_NE(test::find_refused(registry, plugin_file(kGoodDir, "test_point_on_plane")), nullptr);
  // The other plugins of the losing folder are unaffected.
  EXPECT_NE(registry.find("test_fixed_in_object"), nullptr);
}

}  // namespace
}  // namespace contactid
