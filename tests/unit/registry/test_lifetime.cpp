// Objects keep their library loaded (STYLE.md pattern 6), the registry does
// not leak libraries, and a plugin built with the helper's settings exports
// nothing but its entry alias.
#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <sstream>

#include "registry_test_support.hpp"

namespace contactid {
namespace {

namespace fs = std::filesystem;
using test::kGoodDir;
using test::plugin_file;

// Whether the dynamic loader still has `file` mapped. RTLD_NOLOAD never
// loads; a successful probe adds a reference, which is dropped at once.
bool is_loaded(const fs::path& file) {
  void* probe = ::dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (probe == nullptr) return false;
  ::dlclose(probe);
  return true;
}

bool describe_flipped(const ContactModel& model) {
  const double flipped[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  const double p[3] = {0, 0, 0};
  double c_g[3] = {}, b_g[6] = {}, c_w[3] = {}, b_w[6] = {}, g[12] = {};
  return model.describe(PoseView{0.0, flipped, p}, ContactPointAffine{c_g, b_g, c_w, b_w, g}) &&
         b_g[5] == 1.0 && b_w[2] == 1.0;
}

const fs::path kModelFile = plugin_file(kGoodDir, "test_point_on_plane");
const fs::path kMotionFile = plugin_file(kGoodDir, "test_fixed_in_object");

TEST(PluginLifetime, ObjectOutlivesTheRegistryAndUnloadsWithTheLastObject) {
  ASSERT_FALSE(is_loaded(kModelFile)) << "precondition: not loaded before the test";
  std::shared_ptr<ContactModel> model;
  std::shared_ptr<ContactModel> second;
  {
    const Registry registry = Registry::with_search_path({kGoodDir});
    model = registry.create_contact_model("test_point_on_plane");
    second = registry.create_contact_model("test_point_on_plane");
    EXPECT_TRUE(is_loaded(kModelFile));
  }
  ASSERT_TRUE(is_loaded(kModelFile)) << "the registry is gone but objects still need the code";
  EXPECT_STREQ(model->descriptor().name, "test_point_on_plane");
  EXPECT_TRUE(describe_flipped(*model));

  model.reset();
  EXPECT_TRUE(is_loaded(kModelFile)) << "one object is still alive";
  EXPECT_TRUE(describe_flipped(*second));
  second.reset();
  EXPECT_FALSE(is_loaded(kModelFile)) << "the last object released its library";
}

TEST(PluginLifetime, MotionConstraintsKeepTheirLibraryToo) {
  std::shared_ptr<MotionConstraint> motion;
  {
    const Registry registry = Registry::with_search_path({kGoodDir});
    motion = registry.create_motion_constraint("test_fixed_in_object");
  }
  ASSERT_TRUE(is_loaded(kMotionFile));
  const CoordinateInfo coordinates[] = {{"a", Side::environment, CoordinateKind::axial},
                                        {"b", Side::object, CoordinateKind::axial}};
  std::uint8_t constant[2] = {7, 7};
  motion->classify(coordinates, constant);
  EXPECT_EQ(constant[0], 0);
  EXPECT_EQ(constant[1], 1);
  motion.reset();
  EXPECT_FALSE(is_loaded(kMotionFile));
}

TEST(PluginLifetime, RegistryAloneReleasesEverythingAndWeakPointersDoNotPin) {
  std::weak_ptr<ContactModel> weak;
  {
    const Registry registry = Registry::with_search_path({kGoodDir});
    EXPECT_TRUE(is_loaded(kModelFile));
    weak = registry.create_contact_model("test_point_on_plane");
  }
  EXPECT_TRUE(weak.expired());
  EXPECT_FALSE(is_loaded(kModelFile));
  EXPECT_FALSE(is_loaded(kMotionFile));
}

TEST(PluginLifetime, CopiesOfTheRegistryShareTheLibraries) {
  std::optional<Registry> original(Registry::with_search_path({kGoodDir}));
  const Registry copy = *original;
  original.reset();
  ASSERT_TRUE(is_loaded(kModelFile));
  EXPECT_TRUE(describe_flipped(*copy.create_contact_model("test_point_on_plane")));
}

// `nm -D --defined-only`: the dynamic symbols a file defines itself.
std::set<std::string> exported_symbols(const fs::path& file) {
  const std::string command =
      std::string("'") + CONTACTID_TEST_NM + "' -D --defined-only '" + file.string() + "' 2>&1";
  std::set<std::string> symbols;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return symbols;
  char line[1024];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    std::istringstream fields(line);
    std::string address, type, name;
    if (!(fields >> address >> type >> name)) continue;
    // Linker-made markers (absolute symbols, section bounds) are not code.
    if (type == "A" || name == "_init" || name == "_fini") continue;
    symbols.insert(name);
  }
  ::pclose(pipe);
  return symbols;
}

TEST(PluginSymbols, HelperBuiltPluginExportsOnlyItsEntryAlias) {
  if (std::string(CONTACTID_TEST_NM).empty()) GTEST_SKIP() << "CMake found no nm";
  for (const fs::path& file : {kModelFile, kMotionFile}) {
    EXPECT_THAT(exported_symbols(file), ::testing::ElementsAre("contactid_plugin_entry")) << file;
  }
}

}  // namespace
}  // namespace contactid
