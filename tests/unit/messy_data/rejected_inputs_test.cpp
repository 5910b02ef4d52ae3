// Pose logs that contactid-estimate must refuse: exit code 3 (bad pose data)
// and a message "file:line: reason" that names the offending line, never a
// crash and never an estimate (docs/reliability.md lists each class).
#include <gtest/gtest.h>

#include <cmath>

#include "messy_log.hpp"

namespace contactid::test {
namespace {

constexpr int kInputErrorExit = 3;  // README: exit codes of contactid-estimate

struct Rejection {
  std::size_t line;    ///< the line the message must name
  std::string reason;  ///< a fragment of the reason it must give
};

// Writes `text` as <folder>/messy.csv, estimates it and checks the refusal.
void expect_rejected(const fs::path& folder, const std::string& text, const Rejection& expected) {
  const fs::path input = folder / "messy.csv";
  write_text(input, text);
  const CommandRun run =
      run_estimate("--task " + quoted(kExampleDir / "task.yaml") + " --input " + quoted(input) +
                       " --use-labels --output " + quoted(folder / "RESULT.json"),
                   folder);
  EXPECT_EQ(run.code, kInputErrorExit) << run.output;
  const std::string located = input.string() + ":" + std::to_string(expected.line) + ": ";
  EXPECT_NE(run.output.find(located), std::string::npos) << "expected '" << located << "' in:\n"
                                                         << run.output;
  EXPECT_NE(run.output.find(expected.reason), std::string::npos)
      << "expected '" << expected.reason << "' in:\n"
      << run.output;
  EXPECT_FALSE(fs::exists(folder / "RESULT.json")) << "a refused log must give no result";
}

class RejectedInput : public ::testing::Test {
 protected:
  fs::path folder_ = test_folder("messy_data");
  Trajectory log_ = read_log(simulated_log().poses);
  std::size_t middle_ = middle_of_first(log_, "c1");
};

TEST_F(RejectedInput, DuplicatedTimestamp) {
  log_.samples[middle_].t = log_.samples[middle_ - 1].t;
  expect_rejected(folder_, csv_text(log_), {csv_line_of(middle_), "t must be strictly increasing"});
}

TEST_F(RejectedInput, TimeGoingBackwards) {
  log_.samples[middle_].t = log_.samples[middle_ - 1].t - 0.5;
  expect_rejected(folder_, csv_text(log_), {csv_line_of(middle_), "is not after t = "});
}

TEST_F(RejectedInput, NanRowInTheMiddle) {
  const std::string text =
      replace_line(csv_text(log_), csv_line_of(middle_),
                   std::to_string(log_.samples[middle_].t) + ",nan,nan,nan,nan,nan,nan,nan,c1");
  expect_rejected(folder_, text, {csv_line_of(middle_), "column 'px': NaN is not allowed"});
}

TEST_F(RejectedInput, InfinityInOneField) {
  const PoseSample& s = log_.samples[middle_];
  std::ostringstream row;
  row.precision(17);
  row << s.t << ',' << s.p[0] << ",inf," << s.p[2] << ',' << s.q[0] << ',' << s.q[1] << ','
      << s.q[2] << ',' << s.q[3] << ",c1";
  const std::string text = replace_line(csv_text(log_), csv_line_of(middle_), row.str());
  expect_rejected(folder_, text, {csv_line_of(middle_), "column 'py': infinity is not allowed"});
}

TEST_F(RejectedInput, QuaternionFarFromUnit) {
  for (double& c : log_.samples[middle_].q) c *= 1.01;  // norm 1.01: not rounding
  expect_rejected(folder_, csv_text(log_), {csv_line_of(middle_), "a unit quaternion is required"});
}

TEST_F(RejectedInput, ZeroQuaternion) {
  log_.samples[middle_].q = {0.0, 0.0, 0.0, 0.0};
  expect_rejected(folder_, csv_text(log_), {csv_line_of(middle_), "has norm 0"});
}

// A copy cut off in the middle of the last row: fewer fields than the
// header, and the message says the file looks truncated.
TEST_F(RejectedInput, TruncatedLastLine) {
  std::string text = csv_text(log_);
  text.pop_back();                                    // the final line break
  text.resize(text.rfind(',', text.rfind(',') - 1));  // the last row loses two fields
  expect_rejected(folder_, text, {csv_line_of(log_.size() - 1), "may have been cut short"});
}

// Cut inside the quaternion's last number: the field count is right, but the
// quaternion is no longer unit; the message again says the file looks cut.
TEST_F(RejectedInput, TruncatedInsideTheLastQuaternion) {
  log_.labels.clear();  // qz is then the last field of a row
  log_.samples.back().q = {0.5, 0.5, 0.5, 0.5};
  std::string text = csv_text(log_);
  text.resize(text.size() - 2);  // "...,0.5\n" -> "...,0."
  expect_rejected(folder_, text, {csv_line_of(log_.size() - 1), "may have been cut short"});
}

TEST_F(RejectedInput, RowWithAMissingField) {
  std::string text = csv_text(log_);
  const std::size_t line = csv_line_of(middle_);
  std::size_t begin = 0;
  for (std::size_t i = 1; i < line; ++i) begin = text.find('\n', begin) + 1;
  const std::size_t comma = text.find(',', begin);
  text.erase(comma, text.find(',', comma + 1) - comma);  // drop px
  expect_rejected(folder_, text, {line, "row has 8 fields but the header (line 1) has 9"});
}

}  // namespace
}  // namespace contactid::test
