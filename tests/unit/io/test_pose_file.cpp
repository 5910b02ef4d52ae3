#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "contactid/io/pose_io.hpp"
#include "io_test_support.hpp"

namespace contactid::io {
namespace {

const std::filesystem::path kData =
    std::filesystem::path(CONTACTID_SOURCE_DIR) / "tests/unit/io/data";

void expect_same_poses(const Trajectory& a, const Trajectory& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.samples[i].t, b.samples[i].t);
    EXPECT_EQ(a.samples[i].p, b.samples[i].p);
    EXPECT_EQ(a.samples[i].q, b.samples[i].q);
  }
}

TEST(PoseFile, DispatchesOnExtensionAndSniffsOtherwise) {
  const Trajectory csv = read_pose_file(kData / "insertion.csv");
  const Trajectory tum = read_pose_file(kData / "insertion.tum");
  const Trajectory csv_sniffed = read_pose_file(kData / "insertion_csv_noext");
  const Trajectory tum_sniffed = read_pose_file(kData / "insertion_tum.txt");
  EXPECT_EQ(csv.source, (kData / "insertion.csv").string());
  EXPECT_EQ(tum_sniffed.source, (kData / "insertion_tum.txt").string());
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv.labels, (std::vector<std::string>{"free", "c1", "c1"}));
  EXPECT_EQ(csv_sniffed.labels, csv.labels);
  EXPECT_FALSE(tum.has_labels());
  EXPECT_EQ(tum.samples[0].line, 2u);  // after the comment line
  expect_same_poses(csv, tum);
  expect_same_poses(csv, csv_sniffed);
  expect_same_poses(csv, tum_sniffed);
}

TEST(PoseFile, ExtensionWinsOverContent) {
  // TUM content in a .csv file is parsed as CSV and fails on the header.
  const auto path = std::filesystem::path(CONTACTID_BINARY_DIR) / "test_io_tum_as.csv";
  std::filesystem::copy_file(kData / "insertion.tum", path,
                             std::filesystem::copy_options::overwrite_existing);
  test_support::expect_input_error([&] { read_pose_file(path); }, path.string(), 1,
                                   {"missing required column"});
  std::filesystem::remove(path);
}

TEST(PoseFile, MissingFileNamesThePath) {
  const auto path = kData / "no_such_file.csv";
  test_support::expect_input_error([&] { read_pose_file(path); }, path.string(), 0,
                                   {"cannot open"});
  test_support::expect_input_error([&] { read_pose_file(kData); }, kData.string(), 0,
                                   {"cannot open", "directory"});
}

}  // namespace
}  // namespace contactid::io
