// The contactid-simulate executable: writes files that parse, rejects bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "contactid/io/pose_io.hpp"
#include "contactid/sim/simulate.hpp"
#include "sim_test_helpers.hpp"

namespace contactid::sim {
namespace {

namespace fs = std::filesystem;

class SimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(CONTACTID_BINARY_DIR) / "test-sim-cli" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // Runs the simulator with `args`; returns its exit code, stderr in err().
  int run(const std::string& args) {
    const std::string cmd = std::string("'") + CONTACTID_SIMULATE_EXE + "' " + args + " >'" +
                            (dir_ / "stdout.txt").string() + "' 2>'" +
                            (dir_ / "stderr.txt").string() + "'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string slurp(const std::string& name) const {
    std::ifstream in(dir_ / name);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  std::string err() const { return slurp("stderr.txt"); }
  std::string files() const {
    return "--output '" + (dir_ / "poses.csv").string() + "' --truth '" +
           (dir_ / "truth.json").string() + "'";
  }

  fs::path dir_;
};

TEST_F(SimCli, WritesPosesAndTruthThatParse) {
  ASSERT_EQ(run(files() + " --seed 5 --rate 100 --position-noise 1e-4 --orientation-noise-deg "
                          "0.05 --insertions 2 --clearance-ratio 0.2 --heading-deg=-30"),
            0)
      << err();
  const Trajectory poses = io::read_pose_file(dir_ / "poses.csv");
  const nlohmann::json truth = nlohmann::json::parse(slurp("truth.json"));
  EXPECT_EQ(poses.size(), truth.at("sample_count").get<std::size_t>());
  ASSERT_TRUE(poses.has_labels());
  EXPECT_EQ(test::label_runs(poses).size(), 9u);
  EXPECT_DOUBLE_EQ(truth.at("parameters").at("hole_radius").get<double>(), 0.005 * 1.2);
  EXPECT_DOUBLE_EQ(truth.at("noise").at("orientation_std").get<double>(), 0.05 * kDeg);
  EXPECT_DOUBLE_EQ(truth.at("config").at("heading").get<double>(), -30.0 * kDeg);
  EXPECT_EQ(truth.at("seed").get<int>(), 5);
  EXPECT_EQ(truth.at("rim_points").size(), 4u);
}

// Through the CSV (17 significant digits) the exact stream stays exact.
TEST_F(SimCli, ExactStreamSurvivesTheCsv) {
  ASSERT_EQ(run(files()), 0) << err();
  const Trajectory poses = io::read_pose_file(dir_ / "poses.csv");
  const SimConfig c;
  int c1 = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (poses.labels[i] != "c1") continue;
    ++c1;
    EXPECT_NEAR(test::geometry_of(poses.samples[i], c).lowest.z(), c.surface_height, 1e-12);
  }
  EXPECT_EQ(c1, 150);
}

TEST_F(SimCli, RejectsBadOptionsWithExitCode2) {
  const std::pair<std::string, std::string> cases[] = {
      {"--hole-radius 0.004", "hole_radius"},
      {"--hole-radius 0.005", "hole_radius"},
      {"--rate 0", "rate"},
      {"--rate 20000", "rate"},
      {"--position-noise=-1e-4", "position_noise"},
      {"--orientation-noise-deg=-1", "orientation_noise"},
      {"--insertions 0", "insertions"},
      {"--clearance-ratio 0", "clearance-ratio"},
      {"--clearance-ratio 0.1 --hole-radius 0.006", "not both"},
      {"--orientation-noise 0.001 --orientation-noise-deg 0.05", "not both"},
      {"--rate abc", "rate"},
      {"--no-such-option 1", "no-such-option"},
  };
  for (const auto& [args, expected] : cases) {
    EXPECT_EQ(run(files() + " " + args), 2) << args;
    EXPECT_NE(err().find(expected), std::string::npos) << args << " -> " << err();
  }
  EXPECT_EQ(run("--output '" + (dir_ / "p.csv").string() + "'"), 2);
  EXPECT_NE(err().find("--truth"), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(dir_ / "p.csv"));
}

TEST_F(SimCli, ReportsUnwritableOutput) {
  EXPECT_EQ(run("--output '" + (dir_ / "missing" / "p.csv").string() + "' --truth '" +
                (dir_ / "t.json").string() + "'"),
            1);
  EXPECT_NE(err().find("cannot write"), std::string::npos) << err();
}

// The imperfections' options reach the truth, and bounce samples are labelled
// free in the CSV at the times the truth lists.
TEST_F(SimCli, ImperfectionsAreWrittenToTheTruthAndTheLabels) {
  ASSERT_EQ(run(files() + " --rate 200 --insertions 2 --compliance 4e-6 --bounce-rate 2 "
                          "--bounce-duration 0.05 --bounce-height 1e-4 --rim-slip 1e-4"),
            0)
      << err();
  const Trajectory poses = io::read_pose_file(dir_ / "poses.csv");
  const nlohmann::json truth = nlohmann::json::parse(slurp("truth.json"));
  const nlohmann::json& config = truth.at("config");
  EXPECT_DOUBLE_EQ(config.at("compliance").get<double>(), 4e-6);
  EXPECT_DOUBLE_EQ(config.at("bounce_rate").get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(config.at("bounce_duration").get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(config.at("bounce_height").get<double>(), 1e-4);
  EXPECT_DOUBLE_EQ(config.at("rim_slip").get<double>(), 1e-4);
  const nlohmann::json& bounces = truth.at("bounces");
  ASSERT_FALSE(bounces.empty());
  std::size_t free_inside = 0, inside = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double t = poses.samples[i].t;
    for (const auto& b : bounces) {
      if (t > b.at("t_begin").get<double>() && t < b.at("t_end").get<double>()) {
        ++inside;
        free_inside += poses.labels[i] == "free";
      }
    }
  }
  EXPECT_GT(inside, 0u);
  EXPECT_EQ(free_inside, inside);
}

TEST_F(SimCli, AnImpossibleRimSlipIsABadOption) {
  EXPECT_EQ(run(files() + " --rim-slip 0.01"), 2);
  EXPECT_NE(err().find("rim_slip: 0.01 m exceeds"), std::string::npos) << err();
}

TEST_F(SimCli, HelpAndVersion) {
  EXPECT_EQ(run("--help"), 0);
  EXPECT_NE(slurp("stdout.txt").find("--clearance-ratio"), std::string::npos);
  EXPECT_EQ(run("--version"), 0);
  EXPECT_NE(slurp("stdout.txt").find("contactid-simulate"), std::string::npos);
}

}  // namespace
}  // namespace contactid::sim
