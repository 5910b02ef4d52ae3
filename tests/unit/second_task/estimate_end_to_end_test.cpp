// contactid-estimate --use-labels on the second task's generated data: the
// corner and the cylinder's radius come back exactly from exact poses, and
// within 3 reported std of the truth from noisy ones.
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

const std::string kTask = std::string(CONTACTID_SOURCE_DIR) + "/examples/cylinder_corner/task.yaml";
const char* const kProperties[] = {"corner_x", "corner_y", "corner_z", "cylinder_radius"};

// ctest runs tests in parallel processes: one folder per test.
fs::path test_dir() {
  const fs::path dir = fs::temp_directory_path() / "contactid_second_task" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  return dir;
}

// Runs `command`, returns its exit code; its output goes to `log`.
int run(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Estimate {
  json result;
  json truth;
};

// The data rows of a pose CSV whose label (the last column) is `from` get
// label `to`: a log in which that contact state is never used.
void relabel(const fs::path& csv, const std::string& from, const std::string& to) {
  std::stringstream in(read_text(csv));
  std::string text, line;
  while (std::getline(in, line)) {
    const std::size_t comma = line.rfind(',');
    if (comma != std::string::npos && line.substr(comma + 1) == from)
      line = line.substr(0, comma + 1) + to;
    text += line + "\n";
  }
  std::ofstream(csv) << text;
}

// Generates one log with `generator_args`, optionally turns the samples of
// state `unused` into free ones, estimates it, returns both files.
Estimate generate_and_estimate(const std::string& generator_args, const std::string& unused = "") {
  const fs::path dir = test_dir();
  const fs::path poses = dir / "poses.csv", truth = dir / "truth.json", result = dir / "R.json";
  const fs::path log = dir / "log.txt";
  EXPECT_EQ(run(std::string(CONTACTID_CYLINDER_SIM_EXE) + " --output " + poses.string() +
                    " --truth " + truth.string() + " " + generator_args,
                log),
            0)
      << read_text(log);
  if (!unused.empty()) relabel(poses, unused, "free");
  EXPECT_EQ(
      run(std::string(CONTACTID_ESTIMATE_EXE) + " --task " + kTask + " --input " + poses.string() +
              " --use-labels --output " + result.string() + " --truth " + truth.string(),
          log),
      0)
      << read_text(log);
  std::ifstream r(result), t(truth);
  Estimate e;
  if (r) e.result = json::parse(r);
  if (t) e.truth = json::parse(t);
  return e;
}

bool is_property(const std::string& name) {
  for (const char* p : kProperties)
    if (name == p) return true;
  return false;
}

// Every state's own values of the properties (its unknowns and derived
// quantities), not only the reported best ones: a wrong model whose values
// lose the best-std contest would hide behind the other state.
struct StateValue {
  std::string state, name;
  double value, std;
};
std::vector<StateValue> state_values(const json& result) {
  std::vector<StateValue> out;
  for (const auto& s : result["states"]) {
    for (const auto& [name, u] : s["unknowns"].items())
      if (is_property(name))
        out.push_back({s["state"], name, u["value"].get<double>(), u["std"].get<double>()});
    for (const auto& d : s["derived"])
      out.push_back({s["state"], d["name"], d["value"].get<double>(), d["std"].get<double>()});
  }
  return out;
}

TEST(CylinderTask, ExactPosesGiveTheExactCornerAndRadius) {
  const Estimate e = generate_and_estimate("--cylinder-radius 0.04 --corner-x 0.5 --corner-y -0.1");
  ASSERT_TRUE(e.result.contains("parameters")) << e.result.dump();
  for (const char* name : kProperties) {
    ASSERT_TRUE(e.result["parameters"].contains(name)) << name;
    const double value = e.result["parameters"][name]["value"].get<double>();
    EXPECT_NEAR(value, e.truth["parameters"][name].get<double>(), 1e-9) << name;
  }
  EXPECT_EQ(e.truth["parameters"]["cylinder_radius"].get<double>(), 0.04);
  // Both contact states were estimated, each identifiable on its own, and
  // each state's own values are exact too.
  ASSERT_EQ(e.result["states"].size(), 2u);
  for (const auto& state : e.result["states"])
    EXPECT_TRUE(state["first_pass"]["identifiable"].get<bool>()) << state.dump();
  const auto values = state_values(e.result);
  EXPECT_EQ(values.size(), 7u);  // corner: x, y, z and the derived radius; edge: radius, y, z
  for (const StateValue& v : values)
    EXPECT_NEAR(v.value, e.truth["parameters"][v.name].get<double>(), 1e-9)
        << v.state << ": " << v.name;
}

// Each contact model alone: the other state's samples are relabelled free.
TEST(CylinderTask, CornerAloneGivesTheCornerAndTheRadius) {
  const Estimate e = generate_and_estimate("", "edge");
  ASSERT_EQ(e.result["states"].size(), 1u) << e.result.dump();
  for (const char* name : kProperties) {
    ASSERT_TRUE(e.result["parameters"].contains(name)) << name;
    EXPECT_NEAR(e.result["parameters"][name]["value"].get<double>(),
                e.truth["parameters"][name].get<double>(), 1e-9)
        << name;
    EXPECT_EQ(e.result["two_pass_parameters"][name]["source"], "corner");
    // The radius is derived from the window constants (hypot(u, v)); the
    // refinement derives it again from its own values.
    EXPECT_EQ(e.result["parameters"][name]["source"], "refinement");
  }
}

TEST(CylinderTask, EdgeAloneGivesTheEdgeAndTheRadius) {
  const Estimate e = generate_and_estimate("", "corner");
  ASSERT_EQ(e.result["states"].size(), 1u) << e.result.dump();
  for (const char* name : {"corner_y", "corner_z", "cylinder_radius"}) {
    ASSERT_TRUE(e.result["parameters"].contains(name)) << name;
    EXPECT_NEAR(e.result["parameters"][name]["value"].get<double>(),
                e.truth["parameters"][name].get<double>(), 1e-9)
        << name;
    EXPECT_EQ(e.result["two_pass_parameters"][name]["source"], "edge");
    EXPECT_EQ(e.result["parameters"][name]["source"], "refinement");
  }
  // An edge along x says nothing about where along x the corner is.
  EXPECT_FALSE(e.result["parameters"].contains("corner_x"));
}

class CylinderTaskNoise : public ::testing::TestWithParam<int> {};

TEST_P(CylinderTaskNoise, EveryPropertyIsWithinThreeStdOfTheTruth) {
  const Estimate e = generate_and_estimate(
      "--position-noise 0.00005 --orientation-noise-deg 0.05 "
      "--seed " +
      std::to_string(GetParam()));
  ASSERT_TRUE(e.result.contains("parameters")) << e.result.dump();
  for (const char* name : kProperties) {
    ASSERT_TRUE(e.result["parameters"].contains(name)) << name;
    const auto& p = e.result["parameters"][name];
    const double value = p["value"].get<double>(), std = p["std"].get<double>();
    const double truth = e.truth["parameters"][name].get<double>();
    // A std that is no uncertainty at all, or larger than the noise can
    // explain, would make the 3-std check meaningless.
    EXPECT_GT(std, 1e-6) << name;
    EXPECT_LT(std, 1e-3) << name;
    EXPECT_LE(std::abs(value - truth), 3.0 * std)
        << name << ": " << value << " +- " << std << ", truth " << truth;
  }
  for (const StateValue& v : state_values(e.result)) {
    const double truth = e.truth["parameters"][v.name].get<double>();
    EXPECT_LE(std::abs(v.value - truth), 3.0 * v.std)
        << v.state << ": " << v.name << " " << v.value << " +- " << v.std << ", truth " << truth;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, CylinderTaskNoise, ::testing::Values(1, 2, 3, 4, 5));

}  // namespace

namespace {

// The log shipped in examples/cylinder_corner (the generator's output for
// seed 7, README's commands) still gives its truth.
TEST(CylinderTask, ShippedExampleLogGivesItsTruthWithinThreeStd) {
  const fs::path example = fs::path(CONTACTID_SOURCE_DIR) / "examples" / "cylinder_corner";
  const fs::path result = test_dir() / "R.json", log = test_dir() / "log.txt";
  ASSERT_EQ(run(std::string(CONTACTID_ESTIMATE_EXE) + " --task " + kTask + " --input " +
                    (example / "poses.csv").string() + " --use-labels --output " + result.string() +
                    " --truth " + (example / "truth.json").string(),
                log),
            0)
      << read_text(log);
  std::ifstream r(result), t(example / "truth.json");
  const json estimate = json::parse(r), truth = json::parse(t);
  for (const char* name : kProperties) {
    ASSERT_TRUE(estimate["parameters"].contains(name)) << name;
    const auto& p = estimate["parameters"][name];
    EXPECT_LE(std::abs(p["value"].get<double>() - truth["parameters"][name].get<double>()),
              3.0 * p["std"].get<double>())
        << name;
  }
}

}  // namespace
