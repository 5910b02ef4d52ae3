// contactid-estimate end to end: the DESIGN.md section 2 contract on the
// shipped example, and a distinct exit code with a clear message per failure.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "contactid/io/pose_io.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kExample = std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole";

struct CliRun {
  int code;
  std::string out;
};

// ctest runs every test as its own process, several at once: each test gets
// its own folder.
fs::path test_dir() {
  const fs::path dir = fs::temp_directory_path() / "contactid_app_test" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  return dir;
}

CliRun run_cli(const std::string& args) {
  const std::string log = (test_dir() / "log.txt").string();
  const int status = std::system(
      (std::string(CONTACTID_ESTIMATE_EXE) + " " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

std::string tmp(const std::string& name) { return (test_dir() / name).string(); }

TEST(EstimateCli, ExampleWritesTheContractedOutputs) {
  const CliRun r =
      run_cli("--task " + kExample + "/task.yaml --input " + kExample +
              "/insertion.csv --use-labels --output " + tmp("R.json") + " --segmentation " +
              tmp("S.csv") + " --truth " + kExample + "/truth.json");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(tmp("R.json"));
  const auto j = nlohmann::json::parse(in);
  for (const char* name : {"peg_radius", "peg_length", "surface_height", "hole_center_x",
                           "hole_center_y", "hole_radius"}) {
    ASSERT_TRUE(j["parameters"].contains(name)) << name;
    EXPECT_TRUE(j["parameters"][name]["value"].is_number());
    EXPECT_TRUE(j["parameters"][name]["std"].is_number());
    EXPECT_TRUE(j["parameters"][name]["source"].is_string());
  }
  EXPECT_FALSE(j["segments"].empty());
  EXPECT_TRUE(j["segments"][0].contains("t_begin"));
  EXPECT_FALSE(j["rim_points"].empty());
  EXPECT_EQ(j["rim_points"][0].size(), 2u);
  EXPECT_TRUE(j["circle_fit"]["center"].is_array());
  // SEG.csv: one row per input sample, states named as in the task.
  const auto poses = contactid::io::read_pose_file(kExample + "/insertion.csv");
  std::ifstream seg(tmp("S.csv"));
  std::string line;
  std::getline(seg, line);
  EXPECT_EQ(line, "t,state");
  std::size_t rows = 0;
  while (std::getline(seg, line)) ++rows;
  EXPECT_EQ(rows, poses.size());
  EXPECT_NE(r.out.find("peg_radius"), std::string::npos);
}

TEST(EstimateCli, ThreeInputsAreTrialsOfOnePegAndHole) {
  const std::string in = " --input " + kExample + "/insertion.csv";
  const CliRun r =
      run_cli("--task " + kExample + "/task.yaml" + in + in + in + " --use-labels --output " +
              tmp("R3.json") + " --segmentation " + tmp("S3.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream seg(tmp("S3.csv"));
  std::string header;
  std::getline(seg, header);
  EXPECT_EQ(header, "input,t,state");
}

// The example task with its window and shortest segment in seconds.
std::string task_in_seconds() {
  std::ifstream in(kExample + "/task.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"  window: 30", "  window_seconds: 0.6"},
        {"  min_segment_samples: 10", "  min_segment_seconds: 0.2"}}) {
    const auto at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) yaml.replace(at, from.size(), to);
  }
  const std::string path = tmp("task_seconds.yaml");
  std::ofstream(path) << yaml;
  return path;
}

TEST(EstimateCli, WindowInSecondsIsResolvedAtTheInputRate) {
  const CliRun r = run_cli("--task " + task_in_seconds() + " --input " + kExample +
                           "/insertion.csv --use-labels --output " + tmp("R.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("sampled every 0.02 s: window 30 samples, segments of at least 10 samples"),
            std::string::npos)
      << r.out;
}

// The example's samples with t divided by 10 (500 Hz): the 30-sample window
// spans 0.06 s, and the run says so.
TEST(EstimateCli, AWindowOfAFewMillisecondsIsWarnedAbout) {
  auto log = contactid::io::read_pose_file(kExample + "/insertion.csv");
  for (auto& s : log.samples) s.t /= 10.0;
  const std::string fast = tmp("fast.csv");
  {
    std::ofstream out(fast);
    contactid::io::write_pose_csv(out, log);
  }
  const CliRun r =
      run_cli("--task " + kExample + "/task.yaml --input " + fast + " --output " + tmp("R.json"));
  EXPECT_NE(r.out.find("warning: " + fast +
                       ": the segmentation window of 30 samples spans 0.06 s at this rate"),
            std::string::npos)
      << r.out;
}

TEST(EstimateCli, WindowInSecondsRefusesInputsOfTwoRates) {
  // The example at half its rate: every other sample.
  std::ifstream in(kExample + "/insertion.csv");
  const std::string slow = tmp("half_rate.csv");
  std::ofstream out(slow);
  std::string line;
  for (std::size_t i = 0; std::getline(in, line); ++i)
    if (i % 2 == 0) out << line << '\n';
  out.close();
  const CliRun r =
      run_cli("--task " + task_in_seconds() + " --input " + kExample + "/insertion.csv --input " +
              slow + " --use-labels --output " + tmp("R.json"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(slow + ": recorded every 0.04 s, but"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("needs inputs of one rate"), std::string::npos) << r.out;
}

TEST(EstimateCli, MissingOptionsAreAUsageError) {
  const CliRun r = run_cli("--task " + kExample + "/task.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("missing --input --output"), std::string::npos) << r.out;
}

TEST(EstimateCli, ATaskGivenAsAnOptionFileSaysToUseTask) {
  const CliRun r = run_cli("--config " + kExample + "/task.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--config file '" + kExample + "/task.yaml'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("a task network is given with --task"), std::string::npos) << r.out;
}

TEST(EstimateCli, AThreadCountOutOfRangeIsAUsageError) {
  for (const char* bad : {"-1", "257"}) {
    const CliRun r = run_cli("--task " + kExample + "/task.yaml --input " + kExample +
                             "/insertion.csv --output " + tmp("R.json") + " --threads=" + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.out.find("--threads must be 0 (every core) or a count from 1 to 256, not " +
                         std::string(bad)),
              std::string::npos)
        << r.out;
  }
}

TEST(EstimateCli, BadPoseFileNamesFileLineAndReason) {
  const std::string bad = tmp("bad.csv");
  std::ofstream(bad) << "t,px,py,pz,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.02,0,0,nan,1,0,0,0\n";
  const CliRun r = run_cli("--task " + kExample + "/task.yaml --input " + bad +
                           " --use-labels --output " + tmp("x.json"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(bad + ":3:"), std::string::npos) << r.out;
}

TEST(EstimateCli, BadTaskConfigIsExitFour) {
  const std::string bad = tmp("bad.yaml");
  std::ofstream(bad)
      << "task: x\ncontacts:\n  c1: {model: no_such_plugin, motion: fixed_in_object}\n"
         "states:\n  free: []\n  c1: [c1]\ninitial_state: free\n"
         "transitions:\n  free: [c1]\n  c1: [free]\n";
  const CliRun r = run_cli("--task " + bad + " --input " + kExample +
                           "/insertion.csv --use-labels --output " + tmp("x.json"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("no_such_plugin"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad + ":3"), std::string::npos) << r.out;
}

TEST(EstimateCli, ListPluginsShowsTheProjectPlugins) {
  const CliRun r = run_cli("--list-plugins");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* p :
       {"c1_tangent", "c2_fixed", "c3_tangent", "pivot_on_edge", "slide_along_axis"})
    EXPECT_NE(r.out.find(p), std::string::npos) << p;
}

// A label the task has no state for cannot agree with the automatic
// segmentation anywhere: the run says so, beside the agreement it lowers.
TEST(EstimateCli, ALabelNamingNoStateOfTheTaskIsNoted) {
  std::ifstream in(kExample + "/insertion.csv");
  std::ofstream out(tmp("relabelled.csv"));
  std::string line;
  std::size_t relabelled = 0;
  while (std::getline(in, line)) {
    const auto comma = line.rfind(',');
    if (line.substr(comma + 1) == "c1" && relabelled < 40) {
      line = line.substr(0, comma + 1) + "touching";
      ++relabelled;
    }
    out << line << '\n';
  }
  out.close();
  ASSERT_EQ(relabelled, 40u);
  const CliRun r = run_cli("--task " + kExample + "/task.yaml --input " + tmp("relabelled.csv") +
                           " --output " + tmp("R.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string note = "label 'touching' is not a state of the task";
  EXPECT_NE(r.out.find(note), std::string::npos) << r.out;
  std::ifstream result(tmp("R.json"));
  const auto j = nlohmann::json::parse(result);
  bool noted = false;
  for (const auto& n : j["notes"]) noted = noted || n.get<std::string>().find(note) == 0;
  EXPECT_TRUE(noted) << j["notes"];
  EXPECT_TRUE(j["agreement"]["confusion"].contains("touching"));
  for (const auto& n : j["notes"])
    EXPECT_EQ(n.get<std::string>().find("label 'c1'"), std::string::npos) << n;
}

TEST(EstimateCli, AutomaticSegmentationOfTheExampleAgreesWithItsLabels) {
  const fs::path result = test_dir() / "auto.json", seg = test_dir() / "auto.csv";
  const CliRun r =
      run_cli("--task " + kExample + "/task.yaml --input " + kExample + "/insertion.csv --output " +
              result.string() + " --segmentation " + seg.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("automatic segmentation:"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("see noise, not motion"), std::string::npos) << r.out;  // 0.6 s windows
  std::ifstream in(result);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["run"]["segmentation"], "automatic");
  EXPECT_EQ(j["segmentation"]["method"], "likelihood");
  EXPECT_EQ(j["segmentation"]["boundaries"], "posterior_median");
  EXPECT_TRUE(j["segmentation"]["converged"].get<bool>());
  // Three touch-downs, each moved at most once; the summary says how many.
  const auto moved = j["segmentation"]["onsets_moved"].get<std::size_t>();
  EXPECT_LE(moved, 3u);
  if (moved > 0) {
    EXPECT_NE(r.out.find("  " + std::to_string(moved) + " change(s) from free to a contact moved"),
              std::string::npos)
        << r.out;
  }
  EXPECT_GE(j["agreement"]["per_sample_in_contact"].get<double>(), 0.97);
  EXPECT_EQ(j["agreement"]["boundaries"].size(), 12u);  // three insertions, four changes each
  for (const auto& b : j["agreement"]["boundaries"]) {
    ASSERT_FALSE(b["offset_samples"].is_null()) << b;
    EXPECT_LE(std::abs(b["offset_samples"].get<long>()), 5) << b;
  }
  for (const auto& name : {"peg_radius", "peg_length", "surface_height", "hole_center_x",
                           "hole_center_y", "hole_radius"})
    EXPECT_TRUE(j["parameters"].contains(name)) << name;
  // SEG.csv: t, state, then each state's probability; they sum to 1 and
  // the decoded state is the likeliest almost everywhere.
  std::ifstream seg_in(seg);
  std::string line;
  std::getline(seg_in, line);
  EXPECT_EQ(line, "t,state,p_free,p_c1,p_c2,p_c3,p_c23");
  const std::vector<std::string> names = {"free", "c1", "c2", "c3", "c23"};
  std::size_t rows = 0, decoded_likeliest = 0;
  while (std::getline(seg_in, line)) {
    ++rows;
    std::stringstream fields(line);
    std::string t, state, p;
    std::getline(fields, t, ',');
    std::getline(fields, state, ',');
    double sum = 0.0, best = -1.0;
    std::string likeliest;
    for (const auto& name : names) {
      ASSERT_TRUE(std::getline(fields, p, ',')) << line;
      const double v = std::stod(p);
      EXPECT_GE(v, 0.0);
      sum += v;
      if (v > best) best = v, likeliest = name;
    }
    EXPECT_NEAR(sum, 1.0, 1e-4) << line;
    decoded_likeliest += likeliest == state;
  }
  EXPECT_EQ(rows, contactid::io::read_pose_file(kExample + "/insertion.csv").size());
  EXPECT_GE(static_cast<double>(decoded_likeliest), 0.95 * static_cast<double>(rows));
}

}  // namespace
