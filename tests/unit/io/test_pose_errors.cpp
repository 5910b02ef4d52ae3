// One test per class of bad input: each checks file, line and reason.
#include <gtest/gtest.h>

#include <string>

#include "contactid/io/pose_io.hpp"
#include "io_test_support.hpp"

namespace contactid::io {
namespace {

using test_support::expect_input_error;

const std::string kHeader = "t,px,py,pz,qw,qx,qy,qz\n";
const std::string kRow = "0,0,0,0,1,0,0,0\n";

auto csv(const std::string& text, const std::string& name = "bad.csv") {
  return [text, name] { parse_pose_csv(text, name); };
}
auto tum(const std::string& text, const std::string& name = "bad.tum") {
  return [text, name] { parse_pose_tum(text, name); };
}

TEST(PoseErrors, EmptyFile) {
  expect_input_error(csv(""), "bad.csv", 0, {"no pose samples", "empty"});
  expect_input_error(csv("\n  \r\n"), "bad.csv", 0, {"no pose samples", "empty"});
  expect_input_error(tum(""), "bad.tum", 0, {"no pose samples", "empty"});
  expect_input_error(tum("# only a comment\n\n"), "bad.tum", 0, {"no pose samples"});
}

TEST(PoseErrors, HeaderOnly) {
  expect_input_error(csv(kHeader), "bad.csv", 0, {"no pose samples", "header", "line 1"});
  expect_input_error(csv("\n" + kHeader + "\n\n"), "bad.csv", 0, {"no pose samples", "line 2"});
}

TEST(PoseErrors, MissingRequiredColumnIsNamedWithTheHeaderFound) {
  expect_input_error(csv("\ntime,px,py,pz,qw,qx,qy,qz\n" + kRow), "bad.csv", 2,
                     {"missing required column 't'", "time,px,py,pz,qw,qx,qy,qz"});
  expect_input_error(csv("t,px,py,pz,qx,qy\n0,0,0,0,0,0\n"), "bad.csv", 1,
                     {"'qw', 'qz'", "t,px,py,pz,qx,qy"});
}

TEST(PoseErrors, DuplicateColumnName) {
  expect_input_error(csv("t,px,py,pz,qw,qx,qy,qz,px\n0,0,0,0,1,0,0,0,0\n"), "bad.csv", 1,
                     {"duplicate column name 'px'", "columns 2 and 9"});
}

TEST(PoseErrors, RowWithFewerOrMoreFieldsThanTheHeader) {
  expect_input_error(csv(kHeader + kRow + "1,0,0,0,1,0,0\n"), "bad.csv", 3, {"7 fields", "has 8"});
  expect_input_error(csv(kHeader + "0,0,0,0,1,0,0,0,9\n"), "bad.csv", 2, {"9 fields", "has 8"});
}

TEST(PoseErrors, NonNumericField) {
  expect_input_error(csv(kHeader + kRow + "1,abc,0,0,1,0,0,0\n"), "bad.csv", 3,
                     {"column 'px': 'abc' is not a number"});
  expect_input_error(csv(kHeader + "0,0,0,0,1,0,0,1.5x\n"), "bad.csv", 2,
                     {"column 'qz': '1.5x' is not a number"});
  expect_input_error(csv(kHeader + "0,0,,0,1,0,0,0\n"), "bad.csv", 2,
                     {"column 'py': '' is not a number"});
  expect_input_error(csv(kHeader + "0,0,0,1e999,1,0,0,0\n"), "bad.csv", 2,
                     {"column 'pz'", "out of range"});
}

TEST(PoseErrors, MalformedQuotes) {
  expect_input_error(csv(kHeader + "0,0,0,0,1,0,0,\"0\n"), "bad.csv", 2, {"unterminated quote"});
  expect_input_error(csv(kHeader + "0,0,\"0\"x,0,1,0,0,0\n"), "bad.csv", 2,
                     {"field 3", "after a closing quote"});
}

TEST(PoseErrors, NanOrInfinityNamesTheColumn) {
  expect_input_error(csv(kHeader + kRow + "1,0,0,0,nan,0,0,0\n"), "bad.csv", 3,
                     {"column 'qw'", "NaN"});
  expect_input_error(csv(kHeader + "-inf,0,0,0,1,0,0,0\n"), "bad.csv", 2,
                     {"column 't'", "infinity"});
  expect_input_error(tum("0 0 0 0 0 0 0 1\n1 0 inf 0 0 0 0 1\n"), "bad.tum", 2,
                     {"column 'ty'", "infinity"});
  expect_input_error(tum("0 0 0 0 NaN 0 0 1\n"), "bad.tum", 1, {"column 'qx'", "NaN"});
}

TEST(PoseErrors, QuaternionFarFromUnitStatesItsNorm) {
  expect_input_error(csv(kHeader + kRow + "1,0,0,0,0.9,0,0,0\n"), "bad.csv", 3,
                     {"quaternion", "norm 0.9"});
  expect_input_error(csv(kHeader + "0,0,0,0,0,0,0,0\n"), "bad.csv", 2, {"norm 0"});
  // The TUM order puts w last: (x, y, z, w) = (0, 0, 0, 2) is w = 2.
  expect_input_error(tum("0 0 0 0 0 0 0 2\n"), "bad.tum", 1, {"(2, 0, 0, 0)", "norm 2"});
  // Just beyond the tolerance.
  expect_input_error(tum("0 0 0 0 0 0 0 1.0011\n"), "bad.tum", 1, {"norm 1.0011"});
}

TEST(PoseErrors, TimeNotStrictlyIncreasing) {
  expect_input_error(csv(kHeader + "1.5,0,0,0,1,0,0,0\n\n1.5,0,0,0,1,0,0,0\n"), "bad.csv", 4,
                     {"t = 1.5 is not after t = 1.5", "line 2", "strictly increasing"});
  expect_input_error(csv(kHeader + "2,0,0,0,1,0,0,0\n1.25,0,0,0,1,0,0,0\n"), "bad.csv", 3,
                     {"t = 1.25 is not after t = 2", "line 2"});
  expect_input_error(tum("# c\n3 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n"), "bad.tum", 3,
                     {"t = 2 is not after t = 3", "line 2"});
}

TEST(PoseErrors, TumWrongFieldCount) {
  expect_input_error(tum("0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n"), "bad.tum", 2,
                     {"expected 8", "found 7"});
  expect_input_error(tum("0 0 0 0 0 0 0 1 5\n"), "bad.tum", 1, {"expected 8", "found 9"});
  // A CSV row handed to the TUM parser is one field, not eight.
  expect_input_error(tum("0,0,0,0,0,0,0,1\n"), "bad.tum", 1, {"found 1"});
}

TEST(PoseErrors, TumNonNumericField) {
  expect_input_error(tum("0 0 0 0 0 0 0 1\n1 0 0 zz 0 0 0 1\n"), "bad.tum", 2,
                     {"column 'tz': 'zz' is not a number"});
}

}  // namespace
}  // namespace contactid::io
