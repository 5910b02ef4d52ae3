// Running contactid-simulate and contactid-estimate as a user would, for the
// robot suites.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "robot_test_support.hpp"

namespace contactid::test {

inline const std::string kExamples = std::string(CONTACTID_SOURCE_DIR) + "/examples";

struct AppRun {
  int code;
  std::string output;  ///< stdout and stderr
};

inline AppRun run_app(const std::string& exe, const std::string& args,
                      const std::filesystem::path& log) {
  const int status =
      std::system(("exec " + exe + " " + args + " > '" + log.string() + "' 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

inline AppRun estimate(const std::string& args, const std::filesystem::path& dir) {
  return run_app(CONTACTID_ESTIMATE_EXE, args, dir / "estimate.log");
}

inline AppRun simulate(const std::string& args, const std::filesystem::path& dir) {
  return run_app(CONTACTID_SIMULATE_EXE, args, dir / "simulate.log");
}

inline std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// examples/peg_in_hole/task.yaml with `robot_block` appended.
inline std::string task_with_robot(const std::filesystem::path& dir,
                                   const std::string& robot_block) {
  return write_file(dir / "task.yaml",
                    read_all(kExamples + "/peg_in_hole/task.yaml") + robot_block);
}

/// The robot: block of the end-to-end runs: `sigma` rad on every joint of
/// the example arm and a tool offset (G 5 cm beyond the flange, turned 0.3 rad).
inline std::string robot_block(double sigma) {
  std::ostringstream s;
  s << "robot:\n  tool_offset: {xyz: [0, 0, 0.05], rpy: [0, 0, 0.3]}\n  joint_noise:\n";
  for (const auto& j : kUr5Joints) s << "    " << j << ": " << sigma << "\n";
  return s.str();
}

inline const std::string kArm = "--robot " + kUr5 + " --base base_link --tool tool0";
inline const std::string kSimTool = " --tool-xyz 0,0,0.05 --tool-rpy 0,0,0.3";
inline const std::string kIkSeed = " --ik-seed=0,-1.2,1.6,-1.97,-1.57,0";

}  // namespace contactid::test
