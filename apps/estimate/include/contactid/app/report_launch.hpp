// contactid-estimate --report DIR: after RESULT.json and SEG.csv are written,
// run contactid-report (apps/report) on them. The report is a separate
// program (Python + matplotlib) so that the estimator itself needs neither;
// it is looked for beside the running executable, as in a build tree
// (build/bin) and an install (<prefix>/bin) alike.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace contactid::app {

/// Exit code of contactid-estimate when the estimate was written but its
/// report failed (exit_codes.hpp has the estimator's own codes 0-7).
inline constexpr int kReportFailed = 8;

struct ReportRequest {
  std::filesystem::path directory;  ///< --report DIR
  std::string result;               ///< RESULT.json written
  std::string segmentation;         ///< SEG.csv written
  std::vector<std::string> inputs;  ///< the pose files, in order
  std::string task;
  std::string truth;  ///< empty: no truth
};

/// Where SEG.csv goes when --report is given without --segmentation: DIR/SEG.csv
/// (DIR is created). \throw InputError when DIR cannot be created.
std::string report_segmentation_path(const std::filesystem::path& directory);

/// Where contactid-report should be: beside the running executable (/proc/self/exe).
std::filesystem::path report_program_path();

/// Runs contactid-report on the request and waits for it. Its output is the
/// estimator's. Returns true when it succeeded; otherwise prints why to
/// stderr ("the report failed ...", naming the program and its exit code)
/// and returns false.
bool launch_report(const ReportRequest& request);

}  // namespace contactid::app
