// Running the apps as a user would, for the reliability suites (messy_data,
// faulty_plugins, determinism): a per-test folder, a command's exit code and
// output, whole-file text I/O.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace contactid::test {

namespace fs = std::filesystem;

inline const fs::path kExampleDir = fs::path(CONTACTID_SOURCE_DIR) / "examples" / "peg_in_hole";
inline const fs::path kEstimateExe = CONTACTID_ESTIMATE_EXE;

/// A fresh folder for the running test: ctest runs tests in parallel, each in
/// its own process, so every test writes only below its own folder.
inline fs::path test_folder(const std::string& suite) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const fs::path dir = fs::temp_directory_path() / ("contactid_" + suite) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

struct CommandRun {
  int code;            ///< exit code; -N when killed by signal N (a crash)
  std::string output;  ///< stdout and stderr together
};

/// Runs `command` through the shell, its output captured in `log`.
inline CommandRun run_command(const std::string& command, const fs::path& log) {
  // exec: a crash of the command is its own signal, not the shell's exit code.
  const int status = std::system(("exec " + command + " > '" + log.string() + "' 2>&1").c_str());
  const int code = WIFEXITED(status)     ? WEXITSTATUS(status)
                   : WIFSIGNALED(status) ? -WTERMSIG(status)
                                         : -1000;
  return {code, read_text(log)};
}

/// contactid-estimate with `arguments`, output in <folder>/estimate.log.
inline CommandRun run_estimate(const std::string& arguments, const fs::path& folder) {
  return run_command(kEstimateExe.string() + " " + arguments, folder / "estimate.log");
}

inline std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

}  // namespace contactid::test
