// Shared by the robot tests: the example arm, a per-test folder, and small
// URDFs written for the validation cases.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace contactid::test {

inline const std::string kUr5 = std::string(CONTACTID_SOURCE_DIR) + "/examples/robot/ur5_like.urdf";
inline const std::vector<std::string> kUr5Joints = {"shoulder_pan_joint", "shoulder_lift_joint",
                                                    "elbow_joint",        "wrist_1_joint",
                                                    "wrist_2_joint",      "wrist_3_joint"};

inline std::filesystem::path robot_test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const auto dir = std::filesystem::temp_directory_path() / "contactid_robot_test" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path.string();
}

}  // namespace contactid::test
