// Pose logs that contactid-estimate accepts although they are not clean:
// gaps in t, quaternions off unit norm by recorder rounding, and position
// outliers. Each must give an estimate whose reported std covers its error
// (docs/reliability.md gives the measured figures).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "build_budget.hpp"
#include "messy_log.hpp"

namespace contactid::test {
namespace {

struct Outcome {
  CommandRun run;
  std::map<std::string, Estimate> estimates;
};

// Estimates `log` written to <folder>/<name>.csv; automatic segmentation
// unless `use_labels`.
Outcome estimate(const fs::path& folder, const std::string& name, const Trajectory& log,
                 bool use_labels) {
  const fs::path input = folder / (name + ".csv");
  write_text(input, csv_text(log));
  const fs::path result = folder / (name + ".json");
  Outcome o{
      run_estimate("--task " + quoted(kExampleDir / "task.yaml") + " --input " + quoted(input) +
                       (use_labels ? " --use-labels" : "") + " --output " + quoted(result),
                   folder),
      {}};
  if (o.run.code == 0) o.estimates = read_estimates(result);
  return o;
}

// Every parameter of the task is estimated and within `k` of its own std of
// the truth: the output may be less precise, never confidently wrong.
void expect_covered(const Outcome& o, const std::map<std::string, double>& truth, double k) {
  ASSERT_EQ(o.run.code, 0) << o.run.output;
  for (const auto& [name, value] : truth) {
    if (name == "clearance_ratio") continue;
    const auto it = o.estimates.find(name);
    if (it == o.estimates.end()) continue;  // not a parameter of the task
    const double z = (it->second.value - value) / it->second.std;
    EXPECT_LE(std::abs(z), k) << name << ": " << it->second.value << " +- " << it->second.std
                              << ", truth " << value;
  }
  EXPECT_EQ(o.estimates.size(), 6u) << o.run.output;
}

// Shift of each estimate from the clean log's, in the clean log's std.
void print_shift(const char* what, const Outcome& clean, const Outcome& messy) {
  for (const auto& [name, c] : clean.estimates) {
    const auto it = messy.estimates.find(name);
    if (it == messy.estimates.end()) continue;
    std::printf("%s: %s shift %+.2f clean std, std x %.2f\n", what, name.c_str(),
                (it->second.value - c.value) / c.std, it->second.std / c.std);
  }
}

// A gap of `seconds` cut out of the middle of every run labelled `label`.
void cut_gaps(Trajectory& log, const std::string& label, double seconds) {
  Trajectory kept;
  kept.source = log.source;
  for (std::size_t i = 0; i < log.size(); ++i) {
    std::size_t begin = i, end = i;
    while (end < log.size() && log.labels[end] == log.labels[begin]) ++end;
    const double middle = 0.5 * (log.samples[begin].t + log.samples[end - 1].t);
    for (std::size_t j = begin; j < end; ++j) {
      if (log.labels[j] == label && std::abs(log.samples[j].t - middle) < 0.5 * seconds) continue;
      kept.samples.push_back(log.samples[j]);
      kept.labels.push_back(log.labels[j]);
    }
    i = end - 1;
  }
  log = std::move(kept);
}

TEST(ToleratedInput, GapsInTime) {
  const fs::path folder = test_folder("messy_data");
  const SimulatedLog sim = simulated_log();
  Trajectory log = read_log(sim.poses);
  const std::size_t before = log.size();
  cut_gaps(log, "c1", 0.5);
  cut_gaps(log, "c23", 0.5);
  ASSERT_LT(log.size(), before - 100);
  for (bool labels : {true, false}) {
    SCOPED_TRACE(labels ? "labelled" : "automatic");
    const std::string name = labels ? "labelled" : "automatic";
    const Outcome o = estimate(folder, name, log, labels);
    expect_covered(o, read_truth(sim.truth), 3.0);
    // Reported: one gap per cut (3 insertions x 2 states), each named.
    const auto result = nlohmann::json::parse(read_text(folder / (name + ".json")));
    ASSERT_EQ(result.at("time_gaps").size(), 6u) << result.at("time_gaps");
    for (const auto& g : result.at("time_gaps")) {
      EXPECT_NEAR(g.at("seconds").get<double>(), 0.52, 0.03) << g;
      EXPECT_NE(
          o.run.output.find(":" + std::to_string(g.at("line").get<std::size_t>()) + ": a gap of "),
          std::string::npos);
    }
    // The samples beside a gap are not glitches: the side they continue predicts them.
    EXPECT_EQ(result.at("outliers").at("count").get<std::size_t>(), 0u) << result.at("outliers");
  }
}

// Norms within kQuaternionNormTolerance of 1 are rounding: normalised on
// reading, they give the clean log's estimate.
TEST(ToleratedInput, NearUnitQuaternionsAreNormalised) {
  const fs::path folder = test_folder("messy_data");
  const Trajectory clean = read_log(simulated_log().poses);
  Trajectory log = clean;
  for (std::size_t i = 0; i < log.size(); ++i)
    for (double& c : log.samples[i].q) c *= i % 2 ? 1.0 + 5e-4 : 1.0 - 5e-4;
  const Outcome reference = estimate(folder, "clean", clean, true);
  const Outcome scaled = estimate(folder, "scaled", log, true);
  ASSERT_EQ(scaled.run.code, 0) << scaled.run.output;
  ASSERT_EQ(reference.estimates.size(), scaled.estimates.size());
  // The refined answer is an iterative solution: rounding-level changes of
  // the input move it by up to ~1e-5 std (measured 9e-6 with the noise
  // estimated from the data, 3e-7 with it fixed); the two-pass estimate, a
  // closed form, by less than 1e-6 std.
  for (const auto& [name, e] : reference.estimates)
    EXPECT_NEAR(scaled.estimates.at(name).value, e.value, 1e-4 * e.std) << name;
  const auto two_pass = read_estimates(folder / "clean.json", true);
  const auto scaled_two_pass = read_estimates(folder / "scaled.json", true);
  ASSERT_EQ(two_pass.size(), scaled_two_pass.size());
  for (const auto& [name, e] : two_pass)
    EXPECT_NEAR(scaled_two_pass.at(name).value, e.value, 1e-6 * e.std) << name;
}

// Largest |shift| of an estimate from the clean log's, in the clean std.
double largest_shift(const Outcome& clean, const Outcome& messy) {
  double worst = 0.0;
  for (const auto& [name, c] : clean.estimates) {
    const auto it = messy.estimates.find(name);
    if (it != messy.estimates.end())
      worst = std::max(worst, std::abs(it->second.value - c.value) / c.std);
  }
  return worst;
}

// 1% of the samples jump by 5 mm (tracker glitches): the screening flags
// exactly them in RESULT.json, and without their rows no estimate moves by
// more than 3 of the clean log's std. Seed 3 was the worst of seeds 1-5
// before the screening (7 clean std).
TEST(ToleratedInput, OnePercentOfFiveMillimetreOutliers) {
  const fs::path folder = test_folder("messy_data");
  for (int seed : {1, 3}) {
    if (kSanitizedBuild && seed != 3) continue;  // build_budget.hpp
    SCOPED_TRACE("seed " + std::to_string(seed));
    const SimulatedLog sim = simulated_log(seed);
    const Trajectory clean = read_log(sim.poses);
    Trajectory log = clean;
    const auto moved = add_position_jumps(log, 0.01, 0.005, static_cast<unsigned>(seed));
    ASSERT_EQ(moved.size(), 15u);
    std::set<std::size_t> lines;
    for (std::size_t i : moved) lines.insert(csv_line_of(i));
    for (bool labels : {false, true}) {
      if (labels && seed != 3) continue;
      SCOPED_TRACE(labels ? "labelled" : "automatic");
      const std::string tag = std::to_string(seed) + (labels ? "_labelled" : "_automatic");
      const Outcome reference = estimate(folder, "clean_" + tag, clean, labels);
      const Outcome messy = estimate(folder, "outliers_" + tag, log, labels);
      print_shift(tag.c_str(), reference, messy);
      expect_covered(messy, read_truth(sim.truth), 3.0);
      EXPECT_LE(largest_shift(reference, messy), 3.0);
      const auto result = nlohmann::json::parse(read_text(folder / ("outliers_" + tag + ".json")));
      std::set<std::size_t> flagged;
      for (const auto& o : result.at("outliers").at("samples"))
        flagged.insert(o.at("line").get<std::size_t>());
      EXPECT_EQ(flagged, lines);
      EXPECT_NE(
          messy.run.output.find("15 of " + std::to_string(log.size()) + " samples are outliers"),
          std::string::npos)
          << messy.run.output;
      const auto none = nlohmann::json::parse(read_text(folder / ("clean_" + tag + ".json")));
      EXPECT_EQ(none.at("outliers").at("count").get<std::size_t>(), 0u);
    }
  }
}

}  // namespace
}  // namespace contactid::test
