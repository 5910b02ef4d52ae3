// The report beyond the default run: labelled segmentation over several inputs,
// a report that fails after the estimate is written, and contactid-report on
// its own refusing a SEG.csv that does not belong to the input.
#include <gtest/gtest.h>

#include "report_test_support.hpp"

namespace {

using namespace report_test;

const std::string kInsertion = kExample + "/insertion.csv";

// Two trials (the shipped log twice), segmented by their label column: SEG.csv
// has an input column, the figures one column of panels per input, and the
// drawn states are SEG.csv's for both.
TEST(ReportModes, LabelledRunOverTwoInputs) {
  const fs::path dir = test_dir();
  const fs::path report = dir / "report", seg = dir / "SEG.csv";
  const Outcome est = run(std::string(CONTACTID_ESTIMATE_EXE) + " --task " + kTask + " --input " +
                              kInsertion + " --input " + kInsertion + " --use-labels --output " +
                              (dir / "RESULT.json").string() + " --segmentation " + seg.string() +
                              " --report " + report.string(),
                          dir / "estimate.log");
  ASSERT_EQ(est.code, 0) << est.output;
  EXPECT_FALSE(fs::exists(report / "SEG.csv")) << "--segmentation was given: it goes there";
  for (const char* figure : kFigures)
    for (const char* ext : {".png", ".svg", ".csv"})
      EXPECT_TRUE(fs::is_regular_file(report / (std::string(figure) + ext))) << figure << ext;
  const Csv drawn = read_csv(report / "segmentation.csv");
  const Csv written = read_csv(seg);
  ASSERT_EQ(drawn.rows.size(), written.rows.size());
  std::size_t second_input = 0;
  for (std::size_t i = 0; i < drawn.rows.size(); ++i) {
    EXPECT_EQ(drawn.rows[i].at("input"), written.rows[i].at("input")) << i;
    EXPECT_EQ(number(drawn.rows[i].at("t_s")), number(written.rows[i].at("t"))) << i;
    EXPECT_EQ(drawn.rows[i].at("state"), written.rows[i].at("state")) << i;
    EXPECT_EQ(drawn.rows[i].at("disagree"), "0") << "labelled: the states are the labels";
    second_input += drawn.rows[i].at("input") == "1";
  }
  EXPECT_EQ(second_input, drawn.rows.size() / 2);
  // Labelled runs have no window_fits: the acceptance figure draws the
  // windows inside each state's segments, for both inputs.
  const Csv acceptance = read_csv(report / "acceptance.csv");
  std::size_t windows_of_second = 0;
  for (const auto& row : acceptance.rows) windows_of_second += row.at("input") == "1";
  EXPECT_GT(windows_of_second, 0u);
  EXPECT_EQ(windows_of_second * 2, acceptance.rows.size());
}

// The report cannot write its folder (a file is in the way): RESULT.json is
// written all the same, and the estimator says the report failed, with exit 8.
TEST(ReportModes, AFailedReportComesAfterTheResultWithItsOwnExitCode) {
  const fs::path dir = test_dir();
  std::ofstream(dir / "in_the_way") << "a file, not a folder\n";
  const fs::path result = dir / "RESULT.json";
  const Outcome est =
      run(std::string(CONTACTID_ESTIMATE_EXE) + " --task " + kTask + " --input " + kInsertion +
              " --use-labels --output " + result.string() + " --segmentation " +
              (dir / "SEG.csv").string() + " --report " + (dir / "in_the_way" / "report").string(),
          dir / "estimate.log");
  EXPECT_EQ(est.code, 8) << est.output;
  EXPECT_NE(est.output.find("the report failed"), std::string::npos) << est.output;
  EXPECT_NE(est.output.find("in_the_way"), std::string::npos) << "names the folder";
  ASSERT_TRUE(fs::is_regular_file(result));
  EXPECT_TRUE(read_json(result).contains("parameters"));
}

// A SEG.csv whose times are not the input's (another run's) is refused,
// naming SEG.csv and its line, rather than drawn against the wrong poses.
TEST(ReportModes, StandaloneReportRefusesASegmentationOfAnotherInput) {
  const fs::path dir = test_dir();
  std::ofstream(dir / "RESULT.json") << R"({"parameters": {}, "segments": [], "states": []})";
  std::ofstream(dir / "SEG.csv") << "t,state\n0,free\n0.013,free\n";
  const Outcome rep =
      run(std::string(CONTACTID_REPORT_EXE) + " --result " + (dir / "RESULT.json").string() +
              " --segmentation " + (dir / "SEG.csv").string() + " --input " + kInsertion +
              " --task " + kTask + " --output " + (dir / "report").string(),
          dir / "report.log");
  EXPECT_EQ(rep.code, 3) << rep.output;
  EXPECT_NE(rep.output.find((dir / "SEG.csv").string() + ":3: t = 0.013"), std::string::npos)
      << rep.output;
  EXPECT_FALSE(fs::exists(dir / "report" / "index.html"));
}

}  // namespace
