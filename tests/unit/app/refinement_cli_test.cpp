// contactid-estimate's joint refinement end to end: the "refinement" block of
// RESULT.json on the shipped example (against its truth and the two-pass
// stds), the side-by-side summary, and the block's switch and config errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "build_budget.hpp"
#include "contactid/io/pose_io.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const std::string kExample = std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole";
const char* const kParameters[] = {"peg_radius",    "peg_length",    "surface_height",
                                   "hole_center_x", "hole_center_y", "hole_radius"};

struct CliRun {
  int code;
  std::string out;
};

// ctest runs every test as its own process, several at once: each test gets
// its own folder.
fs::path test_dir() {
  const fs::path dir = fs::temp_directory_path() / "contactid_refinement_cli_test" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  return dir;
}

std::string tmp(const std::string& name) { return (test_dir() / name).string(); }

CliRun run(const std::string& exe, const std::string& args) {
  const std::string log = tmp("log.txt");
  const int status = std::system((exe + " " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

CliRun run_estimate(const std::string& args) { return run(CONTACTID_ESTIMATE_EXE, args); }

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

std::string example_task_text() {
  std::ifstream in(kExample + "/task.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The example task with the first `from` of each pair replaced by its `to`,
/// written to the test's folder.
std::string changed_task(const std::vector<std::pair<std::string, std::string>>& changes) {
  std::string yaml = example_task_text();
  for (const auto& [from, to] : changes) {
    const auto at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) yaml.replace(at, from.size(), to);
  }
  const std::string path = tmp("task.yaml");
  std::ofstream(path) << yaml;
  return path;
}

std::string changed_task(const std::string& from, const std::string& to) {
  return changed_task({{from, to}});
}

std::size_t line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
}

/// The labelled example run, once per test process. Its files go to the
/// folder of the test that runs it first: ctest runs each test as its own
/// process, several at once, and they must not share a file.
struct ExampleRun {
  CliRun cli;
  json result;
};

const ExampleRun& labelled_example() {
  static const ExampleRun run = [] {
    const std::string out = tmp("example_R.json");
    fs::remove(out);
    ExampleRun r{run_estimate("--task " + kExample + "/task.yaml --input " + kExample +
                              "/insertion.csv --use-labels --output " + out + " --truth " +
                              kExample + "/truth.json"),
                 {}};
    if (fs::exists(out)) r.result = read_json(out);
    return r;
  }();
  return run;
}

TEST(RefinementCli, ExampleRefinesEveryParameterWithinItsStdOfTheTruth) {
  const ExampleRun& run = labelled_example();
  ASSERT_EQ(run.cli.code, 0) << run.cli.out;
  const json& j = run.result;
  ASSERT_TRUE(j.contains("refinement")) << j.dump(2);
  const json& r = j["refinement"];
  EXPECT_FALSE(r["skipped"].get<bool>());
  ASSERT_TRUE(r["identifiable"].get<bool>()) << r.dump(2);
  EXPECT_TRUE(r["converged"].get<bool>()) << r.dump(2);
  EXPECT_EQ(r["noise"]["source"], "estimated");  // the example has no noise: block
  EXPECT_GT(r["noise"]["position_std"].get<double>(), 0.0);
  const json truth = read_json(kExample + "/truth.json")["parameters"];
  for (const char* name : kParameters) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(r["parameters"].contains(name)) << r.dump(2);
    const json& p = r["parameters"][name];
    const double value = p["value"].get<double>(), std = p["std"].get<double>();
    const double crlb = p["crlb_std"].get<double>();
    ASSERT_GT(std, 0.0);
    ASSERT_GT(crlb, 0.0);
    EXPECT_LE(std::abs(value - truth[name].get<double>()), 4.0 * std)
        << "refined " << value << " +- " << std << ", truth " << truth[name];
    // It starts where the two-pass estimate ended, which RESULT.json keeps
    // beside the answer; the answer (`parameters`) is the refined value.
    const json& two_pass = j["two_pass_parameters"][name];
    EXPECT_EQ(p["start"].get<double>(), two_pass["value"].get<double>());
    EXPECT_NEAR(p["two_pass_std_over_crlb"].get<double>(), two_pass["std"].get<double>() / crlb,
                1e-9);
    EXPECT_EQ(j["parameters"][name]["value"].get<double>(), value);
    EXPECT_EQ(j["parameters"][name]["std"].get<double>(), std);
    EXPECT_EQ(j["parameters"][name]["source"], "refinement");
  }
  // The lengths the two-pass estimate gets from one state each are the ones
  // the joint problem tightens most.
  for (const char* name : {"peg_length", "surface_height"})
    EXPECT_LT(r["parameters"][name]["std"].get<double>(),
              j["two_pass_parameters"][name]["std"].get<double>())
        << name;
  EXPECT_GT(r["samples"].get<std::size_t>(), 0u);
  EXPECT_GT(r["residuals"].get<std::size_t>(), r["unknowns"].get<std::size_t>());
  EXPECT_NEAR(r["dof"].get<double>(), r["residuals"].get<double>() - r["unknowns"].get<double>(),
              1e-9);
  EXPECT_GE(r["std_scale"].get<double>(), 1.0);
  EXPECT_GE(r["condition_number"].get<double>(), 1.0);
  EXPECT_GE(r["iterations"].get<int>(), 0);
  EXPECT_FALSE(r["states"].empty());
  EXPECT_TRUE(r["notes"].is_array());
}

TEST(RefinementCli, TheContractedKeysStayAsTheyWere) {
  const ExampleRun& run = labelled_example();
  ASSERT_EQ(run.cli.code, 0) << run.cli.out;
  for (const char* name : kParameters) {
    const json& p = run.result["parameters"][name];
    EXPECT_TRUE(p["value"].is_number()) << name;
    EXPECT_TRUE(p["std"].is_number()) << name;
    EXPECT_TRUE(p["source"].is_string()) << name;
    EXPECT_FALSE(p.contains("crlb_std")) << name;  // the refinement's own keys stay in its block
  }
}

TEST(RefinementCli, TheSummaryShowsBothEstimatesBesideTheTruth) {
  const ExampleRun& run = labelled_example();
  ASSERT_EQ(run.cli.code, 0) << run.cli.out;
  const std::string& out = run.cli.out;
  const auto table = out.find("joint refinement (");
  ASSERT_NE(table, std::string::npos) << out;
  const auto header = out.find("two-pass", table);
  ASSERT_NE(header, std::string::npos) << out;
  const std::string header_line = out.substr(header, out.find('\n', header) - header);
  for (const char* column : {"refined", "std/CRLB", "truth", "error/std"})
    EXPECT_NE(header_line.find(column), std::string::npos) << column << " in " << header_line;
  for (const char* name : kParameters)
    EXPECT_NE(out.find(std::string("  ") + name, header), std::string::npos) << name;
}

TEST(RefinementCli, AutomaticSegmentationIsRefinedWithItsNoise) {
  const CliRun r = run_estimate("--task " + kExample + "/task.yaml --input " + kExample +
                                "/insertion.csv --output " + tmp("R.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = read_json(tmp("R.json"));
  ASSERT_TRUE(j.contains("refinement"));
  const json& ref = j["refinement"];
  EXPECT_FALSE(ref["skipped"].get<bool>());
  EXPECT_TRUE(ref["identifiable"].get<bool>()) << ref.dump(2);
  EXPECT_EQ(ref["noise"]["source"], "estimated");
  EXPECT_EQ(ref["parameters"].size(), std::size(kParameters)) << ref.dump(2);
  EXPECT_NE(r.out.find("joint refinement ("), std::string::npos) << r.out;
  // The example's 0.1 s at each inner end of its contact segments: three
  // insertions of c1, c2, c23 at 50 Hz, 5 samples at each of 6 ends.
  EXPECT_EQ(ref["boundary_samples_left_out"].get<std::size_t>(), 3u * 6u * 5u) << ref.dump(2);
  EXPECT_NE(r.out.find(" (90 near the changes of state left out)"), std::string::npos) << r.out;
}

TEST(RefinementCli, TheTasksNoiseBlockWeightsTheLabelledRun) {
  const std::string task = changed_task(
      "# noise:                        # pose noise; estimated from the data when absent\n"
      "#   position_std: 5.0e-5        # m, per axis\n"
      "#   orientation_std: 8.7e-4     # rad, per axis of the rotation vector\n",
      "noise: {position_std: 5.0e-5, orientation_std: 8.7e-4}\n");
  const CliRun r = run_estimate("--task " + task + " --input " + kExample +
                                "/insertion.csv --use-labels --output " + tmp("R.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const json ref = read_json(tmp("R.json"))["refinement"];
  EXPECT_EQ(ref["noise"]["source"], "task");
  EXPECT_EQ(ref["noise"]["position_std"].get<double>(), 5.0e-5);
  EXPECT_EQ(ref["noise"]["orientation_std"].get<double>(), 8.7e-4);
  EXPECT_TRUE(ref["identifiable"].get<bool>()) << ref.dump(2);
}

TEST(RefinementCli, DisabledWritesNoRefinementBlock) {
  const std::string task = changed_task("    enabled: true ", "    enabled: false ");
  const CliRun r = run_estimate("--task " + task + " --input " + kExample +
                                "/insertion.csv --use-labels --output " + tmp("R.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = read_json(tmp("R.json"));
  EXPECT_FALSE(j.contains("refinement")) << j["refinement"].dump(2);
  EXPECT_FALSE(j.contains("two_pass_parameters"));
  EXPECT_TRUE(j["parameters"].contains("peg_length"));
  EXPECT_NE(j["parameters"]["peg_length"]["source"], "refinement");
  EXPECT_NE(r.out.find("joint refinement: off (estimation.refinement.enabled: false)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("joint refinement ("), std::string::npos) << r.out;
}

TEST(RefinementCli, ABadKeyInTheBlockIsAConfigErrorNamingItsLine) {
  const std::string task = changed_task("    huber_scale: 3.0 ", "    huber: 3.0 ");
  const CliRun r = run_estimate("--task " + task + " --input " + kExample +
                                "/insertion.csv --use-labels --output " + tmp("R.json"));
  EXPECT_EQ(r.code, 4) << r.out;
  std::ifstream in(task);
  std::stringstream text;
  text << in.rdbuf();
  const std::string where = task + ":" + std::to_string(line_of(text.str(), "    huber: 3.0")) +
                            ": estimation.refinement.huber: unknown key 'huber'";
  EXPECT_NE(r.out.find(where), std::string::npos) << "expected \"" << where << "\" in:\n" << r.out;
  EXPECT_FALSE(fs::exists(tmp("R.json")));
}

TEST(RefinementCli, ABadValueInTheBlockIsAConfigError) {
  const std::string task = changed_task("    max_iterations: 100 ", "    max_iterations: 0 ");
  const CliRun r = run_estimate("--task " + task + " --input " + kExample +
                                "/insertion.csv --use-labels --output " + tmp("R.json"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("estimation.refinement.max_iterations: must be at least 1 (got 0)"),
            std::string::npos)
      << r.out;
}

// Exact poses have no noise to weight the residuals with: the two-pass
// result stands and the refinement says why it was skipped. The noise
// estimated from a simulated exact log is the cubic prediction's own error
// (3e-8 m); a log that holds still for most of its length leaves round-off
// (1e-17), which is no noise.
TEST(RefinementCli, ExactDataWithoutANoiseBlockSkipsTheRefinement) {
  const std::string simulated = tmp("exact.csv");
  const CliRun sim =
      run(CONTACTID_SIMULATE_EXE, "--output " + simulated + " --truth " + tmp("truth.json") +
                                      " --position-noise 0 --orientation-noise 0");
  ASSERT_EQ(sim.code, 0) << sim.out;
  const contactid::Trajectory log = contactid::io::read_pose_file(simulated);
  ASSERT_GT(log.size(), 10u);
  contactid::Trajectory still = log;
  still.samples.clear();
  still.labels.clear();
  const double period = log.samples[1].t - log.samples[0].t;
  const std::size_t held = log.size() + 100;  // more than half: the median error is 0
  for (std::size_t i = 0; i < held; ++i) {
    contactid::PoseSample s = log.samples.front();
    s.t = static_cast<double>(i) * period;
    still.samples.push_back(s);
    still.labels.push_back(log.labels.front());
  }
  for (std::size_t i = 0; i < log.size(); ++i) {
    contactid::PoseSample s = log.samples[i];
    s.t += static_cast<double>(held) * period;
    still.samples.push_back(s);
    still.labels.push_back(log.labels[i]);
  }
  const std::string poses = tmp("still_then_exact.csv");
  {
    std::ofstream out(poses);
    contactid::io::write_pose_csv(out, still);
  }
  ASSERT_EQ(log.labels.front(), "free");
  // Outlier screening with no noise would flag every moving sample.
  const std::string task = changed_task("outlier_threshold: 8 ", "outlier_threshold: 0 ");
  const CliRun r = run_estimate("--task " + task + " --input " + poses + " --use-labels --output " +
                                tmp("R.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = read_json(tmp("R.json"));
  ASSERT_TRUE(j.contains("refinement"));
  const json& ref = j["refinement"];
  EXPECT_TRUE(ref["skipped"].get<bool>());
  EXPECT_FALSE(ref["identifiable"].get<bool>());
  EXPECT_NE(ref["reason"].get<std::string>().find("the pose noise is zero"), std::string::npos)
      << ref.dump(2);
  EXPECT_FALSE(ref.contains("parameters"));
  EXPECT_FALSE(j["parameters"].empty());
  EXPECT_FALSE(j.contains("two_pass_parameters"));
  EXPECT_NE(r.out.find("joint refinement: skipped: the pose noise is zero"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("note: joint refinement skipped"), std::string::npos) << r.out;
}

TEST(RefinementCli, TheTiltSearchIsInResultJsonAndTheSummary) {
  // A hole tilted by 1.5 deg, which the rigid pipeline does not segment; a
  // small grid (+-2 deg at 1 deg, halved twice: 41 cells) finds it.
  if (contactid::test::kSanitizedBuild)
    GTEST_SKIP() << "41 pipeline runs, 8 minutes under the sanitizers; TiltSearch.* has the "
                    "search there";
  const std::string log = tmp("tilted.csv"), truth_file = tmp("truth.json");
  const CliRun sim = run(CONTACTID_SIMULATE_EXE,
                         "--insertions 3 --position-noise 5e-5 --orientation-noise-deg 0.05 "
                         "--seed 4 --hole-tilt-x-deg 1.5 --output " +
                             log + " --truth " + truth_file);
  ASSERT_EQ(sim.code, 0) << sim.out;
  const std::string task = changed_task({{"environment_tilt: false", "environment_tilt: true"},
                                         {"tilt_search_deg: 0 ", "tilt_search_deg: 2 "}});
  const CliRun r = run_estimate("--task " + task + " --input " + log + " --output " +
                                tmp("R.json") + " --truth " + truth_file);
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = read_json(tmp("R.json"));
  ASSERT_TRUE(j.contains("tilt_search")) << j.dump(2);
  const json& search = j["tilt_search"];
  ASSERT_TRUE(search["found"].get<bool>()) << search["note"];
  EXPECT_EQ(search["cells"].size(), 41u);
  EXPECT_GE(search["polish_rounds"].get<int>(), 1);
  EXPECT_TRUE(search["polished_without_lift_off"].is_boolean()) << search.dump();
  EXPECT_EQ(search["environment_first"], false) << search.dump();
  // One tilt: no other cells are polished; the start is a cell of the grid.
  EXPECT_EQ(search["other_cells_polished"], 0) << search.dump();
  EXPECT_EQ(search["from_other_cell"], false) << search.dump();
  EXPECT_EQ(search["refinement_fits"], true) << search.dump();
  EXPECT_EQ(search["note"], "") << search.dump();
  ASSERT_EQ(search["start_cell"].size(), 4u);
  bool start_is_a_cell = false;
  for (const json& cell : search["cells"])
    start_is_a_cell = start_is_a_cell || cell["angles"] == search["start_cell"];
  EXPECT_TRUE(start_is_a_cell) << search["start_cell"];
  EXPECT_EQ(search["pivot"].size(), 3u);
  EXPECT_EQ(search["grasp_tilt_x"].get<double>(), 0.0);
  const json truth = read_json(truth_file)["parameters"];
  const json& ex = j["refinement"]["parameters"]["environment_tilt_x"];
  EXPECT_LT(std::abs(ex["value"].get<double>() - truth["environment_tilt_x"].get<double>()),
            3.0 * ex["std"].get<double>())
      << ex.dump();
  // The search's polish has the refined angles already; the refinement proper
  // moves them by a fraction of their std.
  EXPECT_LT(std::abs(ex["value"].get<double>() - search["environment_tilt_x"].get<double>()),
            ex["std"].get<double>());
  for (const char* name : kParameters) {
    const json& p = j["parameters"][name];
    EXPECT_EQ(p["source"], "refinement") << name;
    EXPECT_LT(std::abs(p["value"].get<double>() - truth[name].get<double>()),
              3.0 * p["std"].get<double>())
        << name;
  }
  EXPECT_NE(r.out.find("tilt search (41 cells): start at grasp (0, 0) deg, environment ("),
            std::string::npos)
      << r.out;
  EXPECT_GE(j["agreement"]["per_sample_in_contact"].get<double>(), 0.97);
}

}  // namespace

TEST(RefinementCli, ExactConditionsRefineOneInsertionWhoseRimContactIsTangent) {
  // A real peg: in c2 its side stays tangent to the rim while the heading
  // swings by +-5 deg and the contact slides 0.4 mm along the rim. The c2
  // rows collapse to r ~ 0 there (the task's radius bound rejects them); the
  // exact conditions refine every parameter, the hole included, from one
  // insertion.
  const std::string log = tmp("tangent.csv"), truth_file = tmp("truth.json");
  const CliRun sim = run(CONTACTID_SIMULATE_EXE,
                         "--insertions 1 --exact-rim-tangency --rim-slip 4e-4 --position-noise "
                         "5e-5 --orientation-noise-deg 0.05 --seed 3 --output " +
                             log + " --truth " + truth_file);
  ASSERT_EQ(sim.code, 0) << sim.out;
  const std::string task =
      changed_task({{"exact_conditions: false", "exact_conditions: true"},
                    {"peg_radius:     {min: 0.0,", "peg_radius:     {min: 0.001,"}});
  const CliRun r = run_estimate("--task " + task + " --input " + log + " --output " +
                                tmp("R.json") + " --truth " + truth_file);
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = read_json(tmp("R.json"));
  const json& ref = j["refinement"];
  ASSERT_TRUE(ref["identifiable"].get<bool>()) << ref.dump(2);
  EXPECT_EQ(ref["exact_states"], json::array({"c1", "c2", "c23"})) << ref.dump(2);
  const json truth = read_json(truth_file)["parameters"];
  for (const char* name : kParameters) {
    const json& p = j["parameters"][name];
    EXPECT_EQ(p["source"], "refinement") << name;
    EXPECT_LT(std::abs(p["value"].get<double>() - truth[name].get<double>()),
              3.0 * p["std"].get<double>())
        << name;
  }
  EXPECT_NE(r.out.find("by the contacts' exact conditions: c1 c2 c23"), std::string::npos) << r.out;
}
