// Joint-angle input end to end (issue 9's bars): the simulator writes
// insertions as joint logs of the example arm through inverse kinematics with
// encoder noise; the estimator reads them with the URDF, automatic
// segmentation, the example task plus a robot: block.
//
// Bars, for the answer (RESULT.json `parameters`: the joint refinement,
// weighted by each sample's pose covariance through the arm): every estimate
// within 3 reported std of the truth; over 16 seeds the spread of the
// estimates within +-30% of the reported std (RMS over the seeds), for every
// parameter. The two-pass estimate (`two_pass_parameters`) is held to the same
// bars except the hole centre's lower one: its reported std is larger than
// its spread by about 1.7x (0.59-0.60 here; 0.96-1.22 with pose noise of the
// same size), docs/robot-input.md says why.
//
// 16 seeds because with n seeds the spread itself is uncertain by about
// 1/sqrt(2 (n - 1)): 27% for 8 seeds, as wide as the bar. Two seeds run at
// once (two cores) to keep the test near 20 s. Under the sanitizers
// (tests/support/build_budget.hpp) 2 seeds, which check memory, not
// calibration: the spread bars are skipped there.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "build_budget.hpp"
#include "robot_cli_support.hpp"

namespace contactid::test {
namespace {

constexpr double kJointNoise = 1e-4;  // rad per joint (0.0057 deg)
constexpr int kSeeds = for_this_build(16, 2);
const std::vector<std::string> kParameters = {"peg_radius",    "peg_length",    "surface_height",
                                              "hole_center_x", "hole_center_y", "hole_radius"};
const std::vector<std::string> kCentre = {"hole_center_x", "hole_center_y"};

struct SeedRun {
  AppRun simulation{-1, ""}, estimation{-1, ""};
  std::map<std::string, double> value, std, truth;
  std::map<std::string, double> refined_value, refined_std;  ///< the joint refinement's
  std::string refinement_noise;
  double position_noise = 0.0;
  bool noise_used = false;
};

// No gtest assertions here: it runs on two threads; the test checks the result.
SeedRun run_seed(int seed, const std::filesystem::path& dir, const std::string& task) {
  const std::string s = std::to_string(seed);
  const auto joints = dir / ("joints_" + s + ".csv");
  const auto truth = dir / ("truth_" + s + ".json");
  const auto result = dir / ("result_" + s + ".json");
  SeedRun r;
  r.simulation = run_app(CONTACTID_SIMULATE_EXE,
                         "--output " + (dir / ("poses_" + s + ".csv")).string() + " --truth " +
                             truth.string() + " --insertions 3 --seed " + s + " --joint-output " +
                             joints.string() + " " + kArm + kSimTool + kIkSeed + " --joint-noise " +
                             std::to_string(kJointNoise),
                         dir / ("simulate_" + s + ".log"));
  if (r.simulation.code != 0) return r;
  r.estimation = run_app(CONTACTID_ESTIMATE_EXE,
                         "--task " + task + " --input " + joints.string() + " --output " +
                             result.string() + " " + kArm,
                         dir / ("estimate_" + s + ".log"));
  if (r.estimation.code != 0) return r;
  std::ifstream rin(result), tin(truth);
  const auto j = nlohmann::json::parse(rin);
  const auto tj = nlohmann::json::parse(tin);
  const auto& two_pass =
      j.contains("two_pass_parameters") ? j["two_pass_parameters"] : j["parameters"];
  for (const auto& name : kParameters) {
    r.value[name] = two_pass[name]["value"].get<double>();
    r.std[name] = two_pass[name]["std"].get<double>();
    r.truth[name] = tj["parameters"][name].get<double>();
  }
  // The answer, `parameters`, is the refinement's wherever it determined one.
  for (const auto& name : kParameters)
    if (j["parameters"][name]["source"] == "refinement") {
      r.refined_value[name] = j["parameters"][name]["value"].get<double>();
      r.refined_std[name] = j["parameters"][name]["std"].get<double>();
    }
  r.refinement_noise = j["refinement"]["noise"]["source"].get<std::string>();
  r.position_noise = j["robot"]["joint_noise"]["position_std"].get<double>();
  r.noise_used = j["robot"]["joint_noise"]["used_by_pipeline"].get<bool>();
  return r;
}

using Values = std::map<std::string, double> SeedRun::*;

// Every estimate within 3 reported std of the truth; over the seeds, the
// spread within +-30% of the reported std (RMS over the seeds), its lower
// bar only when `lower_bar`.
void check_calibration(const std::vector<SeedRun>& runs, const std::string& name, Values value,
                       Values std, const char* which, bool lower_bar) {
  double mean = 0.0, mean_var = 0.0, worst_z = 0.0;
  const double n = static_cast<double>(runs.size());
  for (const auto& e : runs) {
    const double v = (e.*value).at(name), s = (e.*std).at(name);
    const double z = (v - e.truth.at(name)) / s;
    EXPECT_LT(std::abs(z), 3.0) << which << " " << v << " +- " << s << ", truth "
                                << e.truth.at(name);
    worst_z = std::max(worst_z, std::abs(z));
    mean += v / n;
    mean_var += s * s / n;
  }
  double spread = 0.0;
  for (const auto& e : runs) spread += std::pow((e.*value).at(name) - mean, 2) / (n - 1);
  const double ratio = std::sqrt(spread / mean_var);
  std::printf(
      "%-8s %-15s spread %.3g m, reported std %.3g m, spread/std %.2f, bias %+.2f std, "
      "worst |z| %.2f\n",
      which, name.c_str(), std::sqrt(spread), std::sqrt(mean_var), ratio,
      (mean - runs.front().truth.at(name)) / std::sqrt(mean_var), worst_z);
  // Two seeds (sanitizer pass) measure no spread; the 3-std check above stays.
  if (kSanitizedBuild) return;
  if (lower_bar) {
    EXPECT_GT(ratio, 0.7) << which << ": the reported std is too large";
  }
  EXPECT_LT(ratio, 1.3) << which << ": the reported std is too small";
}

TEST(RobotEndToEnd, JointLogsWithEncoderNoiseGiveHonestEstimates) {
  const auto dir = robot_test_dir();
  const std::string task = task_with_robot(dir, robot_block(kJointNoise));
  std::vector<SeedRun> runs(kSeeds);
  for (int first = 0; first < kSeeds; first += 2) {
    std::thread second([&] { runs[first + 1] = run_seed(first + 2, dir, task); });
    runs[first] = run_seed(first + 1, dir, task);
    second.join();
  }
  for (const auto& r : runs) {
    ASSERT_EQ(r.simulation.code, 0) << r.simulation.output;
    ASSERT_EQ(r.estimation.code, 0) << r.estimation.output;
    EXPECT_TRUE(r.noise_used) << "the propagated joint noise must drive the pipeline";
  }

  for (const auto& name : kParameters) {
    SCOPED_TRACE(name);
    const bool centre = std::find(kCentre.begin(), kCentre.end(), name) != kCentre.end();
    // The two-pass estimate; its centre std is too large (see the top).
    check_calibration(runs, name, &SeedRun::value, &SeedRun::std, "two-pass", !centre);
  }
  for (const auto& r : runs)
    EXPECT_EQ(r.refinement_noise, "joints") << "the refinement weighs each sample by its own "
                                               "covariance through the arm";
  for (const auto& name : kParameters) {
    SCOPED_TRACE(name);
    // The joint refinement, weighted by each sample's covariance through the
    // arm: every parameter, the centre included, within both bars.
    for (const auto& r : runs) ASSERT_TRUE(r.refined_value.count(name)) << "not refined";
    check_calibration(runs, name, &SeedRun::refined_value, &SeedRun::refined_std, "refined", true);
  }
  std::printf("%d seeds; joint noise %g rad propagated to %.3g m (RMS position std)\n", kSeeds,
              kJointNoise, runs.front().position_noise);
}

}  // namespace
}  // namespace contactid::test
