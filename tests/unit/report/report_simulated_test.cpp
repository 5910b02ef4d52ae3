// contactid-estimate --report on a simulated insertion, segmented
// automatically: every file of the report is there and valid, index.html
// links only files that exist beside it, and the CSV behind each figure holds
// exactly what RESULT.json, SEG.csv and the input say.
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "contactid/io/pose_io.hpp"
#include "contactid/task/task_config.hpp"
#include "report_test_support.hpp"

namespace {

using namespace report_test;
using nlohmann::json;

struct Rendered {
  fs::path dir, report;
  json result, truth;
  contactid::Trajectory poses;
};

// One simulated insertion, estimated automatically with --report and no
// --segmentation, so SEG.csv must land in the report folder.
Rendered render() {
  Rendered r;
  r.dir = test_dir();
  r.report = r.dir / "report";
  const fs::path poses = r.dir / "poses.csv", truth = r.dir / "truth.json";
  const Outcome sim = run(std::string(CONTACTID_SIMULATE_EXE) + " --output " + poses.string() +
                              " --truth " + truth.string() +
                              " --position-noise 0.00005 --orientation-noise-deg 0.05"
                              " --insertions 3 --seed 11",
                          r.dir / "sim.log");
  EXPECT_EQ(sim.code, 0) << sim.output;
  const Outcome est = run(std::string(CONTACTID_ESTIMATE_EXE) + " --task " + kTask + " --input " +
                              poses.string() + " --output " + (r.dir / "RESULT.json").string() +
                              " --truth " + truth.string() + " --report " + r.report.string(),
                          r.dir / "estimate.log");
  EXPECT_EQ(est.code, 0) << est.output;
  EXPECT_NE(est.output.find("report: " + (r.report / "index.html").string()), std::string::npos)
      << est.output;
  r.result = read_json(r.dir / "RESULT.json");
  r.truth = read_json(truth);
  r.poses = contactid::io::read_pose_file(poses);
  return r;
}

void expect_files_valid(const Rendered& r) {
  SCOPED_TRACE("files");
  std::vector<fs::path> svgs;
  for (const char* name : {"index.html", "parameters.csv", "SEG.csv"})
    EXPECT_TRUE(fs::is_regular_file(r.report / name)) << name;
  for (const char* figure : kFigures) {
    const std::string stem = figure;
    for (const char* ext : {".png", ".svg", ".csv"})
      ASSERT_TRUE(fs::is_regular_file(r.report / (stem + ext))) << stem + ext;
    const std::string png = read_text(r.report / (stem + ".png"));
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << stem;
    svgs.push_back(r.report / (stem + ".svg"));
  }
  // Python's expat-based parser: a real XML parse, and the root must be <svg>.
  std::string command =
      "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as E\n"
      "for f in sys.argv[1:]:\n"
      "    tag = E.parse(f).getroot().tag\n"
      "    assert tag == '{http://www.w3.org/2000/svg}svg', f + ': root ' + tag\"";
  for (const auto& s : svgs) command += " " + s.string();
  const Outcome xml = run(command, r.dir / "xml.log");
  EXPECT_EQ(xml.code, 0) << xml.output;
}

void expect_index_links_local_files(const Rendered& r) {
  SCOPED_TRACE("index.html");
  const std::string page = read_text(r.report / "index.html");
  const std::regex link(R"re((?:href|src)="([^"]*)")re");
  std::set<std::string> linked;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), link); it != std::sregex_iterator();
       ++it) {
    const std::string target = (*it)[1];
    EXPECT_FALSE(target.empty());
    EXPECT_EQ(target.find(':'), std::string::npos) << target << " is not relative";
    EXPECT_NE(target.front(), '/') << target << " is not relative";
    EXPECT_EQ(target.find(".."), std::string::npos) << target << " leaves the folder";
    EXPECT_TRUE(fs::is_regular_file(r.report / target)) << target << " does not exist";
    linked.insert(target);
  }
  for (const char* figure : kFigures)
    for (const char* ext : {".png", ".svg", ".csv"})
      EXPECT_TRUE(linked.count(std::string(figure) + ext)) << figure << ext << " not linked";
}

void expect_segmentation_csv_matches(const Rendered& r) {
  SCOPED_TRACE("segmentation.csv");
  const Csv drawn = read_csv(r.report / "segmentation.csv");
  const Csv seg = read_csv(r.report / "SEG.csv");
  ASSERT_EQ(drawn.rows.size(), r.poses.size());
  ASSERT_EQ(seg.rows.size(), r.poses.size());
  std::size_t disagreements = 0;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    const auto& d = drawn.rows[i];
    const auto& sample = r.poses.samples[i];
    EXPECT_EQ(number(d.at("t_s")), sample.t) << i;
    EXPECT_EQ(number(seg.rows[i].at("t")), sample.t) << i;
    EXPECT_EQ(d.at("state"), seg.rows[i].at("state")) << "sample " << i;
    EXPECT_EQ(d.at("label"), r.poses.labels[i]) << "sample " << i;
    EXPECT_DOUBLE_EQ(number(d.at("x_mm")), sample.p[0] * 1000.0) << i;
    EXPECT_DOUBLE_EQ(number(d.at("z_mm")), sample.p[2] * 1000.0) << i;
    const bool differ = d.at("state") != r.poses.labels[i];
    EXPECT_EQ(d.at("disagree"), differ ? "1" : "0") << i;
    disagreements += differ;
  }
  // The drawn disagreements are the estimator's own count.
  const double agree = r.result["agreement"]["per_sample"].get<double>();
  EXPECT_NEAR(1.0 - double(disagreements) / double(r.poses.size()), agree, 1e-12);
}

// A CSV field holds a JSON number (scaled to the figure's unit) or, for null, nothing.
void expect_field(const std::string& field, const json& value, double scale,
                  const std::string& what) {
  if (value.is_null()) {
    EXPECT_EQ(field, "") << what;
  } else {
    ASSERT_FALSE(field.empty()) << what;
    EXPECT_DOUBLE_EQ(number(field), value.get<double>() * scale) << what;
  }
}

void expect_estimates_csv_matches(const Rendered& r, const contactid::TaskConfig& task) {
  SCOPED_TRACE("estimates.csv");
  const Csv csv = read_csv(r.report / "estimates.csv");
  std::set<std::string> parameters;
  for (const auto& p : task.parameters) parameters.insert(p.name);
  std::size_t finals = 0, truths = 0;
  std::vector<std::map<std::string, std::string>> windows;
  for (const auto& row : csv.rows) {
    const std::string& kind = row.at("kind");
    const std::string& name = row.at("parameter");
    if (kind == "final") {
      ++finals;
      const json& p = r.result["parameters"].at(name);
      expect_field(row.at("value_mm"), p["value"], 1000.0, name);
      expect_field(row.at("std_mm"), p["std"], 1000.0, name);
      EXPECT_EQ(row.at("source"), p["source"].get<std::string>()) << name;
    } else if (kind == "truth") {
      ++truths;
      expect_field(row.at("value_mm"), r.truth["parameters"].at(name), 1000.0, name);
    } else if (kind == "window") {
      windows.push_back(row);
    }
  }
  EXPECT_EQ(finals, r.result["parameters"].size());
  EXPECT_EQ(truths, parameters.size());
  std::size_t k = 0;
  for (const auto& w : r.result["windows"]) {
    if (!w["identifiable"].get<bool>()) continue;
    for (const auto& [name, estimate] : w["estimates"].items()) {
      if (!parameters.count(name)) continue;
      ASSERT_LT(k, windows.size());
      EXPECT_EQ(windows[k].at("parameter"), name);
      EXPECT_EQ(windows[k].at("state"), w["state"].get<std::string>());
      EXPECT_DOUBLE_EQ(number(windows[k].at("t_s")), w["t"].get<double>());
      expect_field(windows[k].at("value_mm"), estimate[0], 1000.0, name);
      expect_field(windows[k].at("std_mm"), estimate[1], 1000.0, name);
      ++k;
    }
  }
  EXPECT_EQ(k, windows.size());
  EXPECT_GT(k, 0u) << "no per-window estimate drawn";
}

void expect_hole_csv_matches(const Rendered& r) {
  SCOPED_TRACE("hole.csv");
  const Csv csv = read_csv(r.report / "hole.csv");
  std::vector<std::map<std::string, std::string>> points;
  bool fitted = false, truth = false;
  for (const auto& row : csv.rows) {
    if (row.at("kind") == "rim_point") points.push_back(row);
    if (row.at("kind") == "fitted_circle") {
      fitted = true;
      const json& c = r.result["circle_fit"];
      expect_field(row.at("x_mm"), c["center"][0], 1000.0, "centre x");
      expect_field(row.at("y_mm"), c["center"][1], 1000.0, "centre y");
      expect_field(row.at("x_std_mm"), c["center_std"][0], 1000.0, "centre x std");
      expect_field(row.at("radius_mm"), c["radius"], 1000.0, "radius");
      expect_field(row.at("radius_std_mm"), c["radius_std"], 1000.0, "radius std");
    }
    if (row.at("kind") == "truth_circle") {
      truth = true;
      expect_field(row.at("radius_mm"), r.truth["parameters"]["hole_radius"], 1000.0, "truth");
    }
  }
  EXPECT_TRUE(fitted);
  EXPECT_TRUE(truth);
  const json& sources = r.result["rim_point_sources"];
  ASSERT_EQ(points.size(), sources.size());
  ASSERT_GT(points.size(), 0u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].at("state"), sources[i]["state"].get<std::string>());
    expect_field(points[i].at("x_mm"), sources[i]["point"][0], 1000.0, "rim x");
    expect_field(points[i].at("y_mm"), sources[i]["point"][1], 1000.0, "rim y");
  }
}

void expect_acceptance_csv_matches(const Rendered& r, const contactid::TaskConfig& task) {
  SCOPED_TRACE("acceptance.csv");
  const Csv csv = read_csv(r.report / "acceptance.csv");
  std::size_t k = 0;
  for (const auto& state : task.states) {
    if (state.contacts.empty()) continue;
    const json& f = r.result["segmentation"]["window_fits"][0]["states"].at(state.name);
    for (std::size_t i = 0; i < f["t"].size(); ++i, ++k) {
      ASSERT_LT(k, csv.rows.size());
      const auto& row = csv.rows[k];
      EXPECT_EQ(row.at("state"), state.name);
      expect_field(row.at("t_s"), f["t"][i], 1.0, "t");
      expect_field(row.at("r2"), f["r2"][i], 1.0, "r2");
      expect_field(row.at("condition_number"), f["condition_number"][i], 1.0, "condition");
      expect_field(row.at("residual_std"), f["residual_std"][i], 1.0, "residual std");
      EXPECT_EQ(row.at("accepted"), f["accepted"][i].get<bool>() ? "1" : "0");
      EXPECT_DOUBLE_EQ(number(row.at("r2_threshold")), task.segmentation.r2_threshold);
      EXPECT_DOUBLE_EQ(number(row.at("condition_limit")), task.segmentation.condition_limit);
    }
  }
  EXPECT_EQ(k, csv.rows.size());
}

// One row per task parameter, in the task's order; those not identified say so.
void expect_parameter_table_matches(const Rendered& r, const contactid::TaskConfig& task) {
  SCOPED_TRACE("parameters.csv");
  const Csv csv = read_csv(r.report / "parameters.csv");
  ASSERT_EQ(csv.rows.size(), task.parameters.size());
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& row = csv.rows[i];
    const std::string& name = task.parameters[i].name;
    EXPECT_EQ(row.at("parameter"), name);
    if (!r.result["parameters"].contains(name)) {
      EXPECT_EQ(row.at("source"), "not identified") << name;
      continue;
    }
    const json& p = r.result["parameters"][name];
    expect_field(row.at("value_mm"), p["value"], 1000.0, name);
    expect_field(row.at("std_mm"), p["std"], 1000.0, name);
    EXPECT_EQ(row.at("source"), p["source"].get<std::string>()) << name;
    expect_field(row.at("truth_mm"), r.truth["parameters"][name], 1000.0, name);
  }
}

TEST(ReportOfASimulatedInsertion, EveryFileIsValidAndDrawsWhatTheRunWrote) {
  const Rendered r = render();
  ASSERT_FALSE(HasFailure());
  const contactid::TaskConfig task = contactid::load_task_config(kTask);
  expect_files_valid(r);
  expect_index_links_local_files(r);
  expect_segmentation_csv_matches(r);
  expect_estimates_csv_matches(r, task);
  expect_hole_csv_matches(r);
  expect_acceptance_csv_matches(r, task);
  expect_parameter_table_matches(r, task);
}

}  // namespace
