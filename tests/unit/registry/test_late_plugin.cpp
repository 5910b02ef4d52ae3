// A plugin compiled after the core, the registry and this test (at run time,
// against nothing but the ABI header and contactid_plugin_api) is found
// through CONTACTID_PLUGIN_PATH and its objects work: the core does not know
// its plugins.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "registry_test_support.hpp"

namespace contactid {
namespace {

namespace fs = std::filesystem;

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() / ("contactid_late_plugin_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(LatePlugin, CompiledAtRunTimeIsFoundThroughTheEnvironmentAndWorks) {
  const TempDir dir;
  const fs::path library = dir.path() / "contactid_plugin_test_late_plugin.so";
  const fs::path log = dir.path() / "compile.log";
  const fs::path api_dir = CONTACTID_PLUGIN_API_DIR;
  // The flags contactid_add_plugin applies; -O0 because only speed of the
  // compile matters here.
  std::ostringstream command;
  command << quoted(CONTACTID_TEST_CXX_COMPILER)
          << " -std=c++20 -shared -fPIC -fvisibility=hidden -fvisibility-inlines-hidden -O0"
          << " -DBOOST_DLL_USE_STD_FS -I" << quoted(CONTACTID_CORE_INCLUDE_DIR) << " -I"
          << quoted(CONTACTID_EIGEN_INCLUDE_DIR) << " -I" << quoted(CONTACTID_BOOST_INCLUDE_DIR)
          << ' ' << quoted(LATE_PLUGIN_SOURCE) << " -o " << quoted(library) << " -L"
          << quoted(api_dir) << " -lcontactid_plugin_api -Wl,-rpath," << quoted(api_dir) << " > "
          << quoted(log) << " 2>&1";
  const int status = std::system(command.str().c_str());
  std::ifstream log_file(log);
  const std::string log_text((std::istreambuf_iterator<char>(log_file)), {});
  ASSERT_EQ(status, 0) << command.str() << "\n" << log_text;

  test::EnvGuard env(kPluginPathVariable, dir.path().string());
  const Registry registry;
  const PluginRecord* record = registry.find("test_late_plugin");
  ASSERT_NE(record, nullptr) << format_plugin_list(registry);
  EXPECT_EQ(record->path, library);
  EXPECT_THAT(record->parameters, ::testing::ElementsAre("wall_position", "reach"));

  const auto model = registry.create_contact_model("test_late_plugin");
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double p[3] = {0.5, 0, 0};
  double c_g[3] = {}, b_g[6] = {}, c_w[3] = {}, b_w[6] = {}, g[6] = {};
  ASSERT_TRUE(model->describe(PoseView{0.0, r, p}, ContactPointAffine{c_g, b_g, c_w, b_w, g}));
  EXPECT_THAT(b_g, ::testing::ElementsAre(0, 0, 0, 1, 0, 0));
  EXPECT_THAT(b_w, ::testing::ElementsAre(1, 0, 0, 0, 0, 0));
  EXPECT_THAT(g, ::testing::ElementsAre(0, 1, 0, 0, 0, 1));
}

}  // namespace
}  // namespace contactid
