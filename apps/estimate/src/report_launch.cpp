#include "contactid/app/report_launch.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <iostream>
#include <system_error>

#include "contactid/errors.hpp"

extern char** environ;

namespace contactid::app {
namespace {

constexpr const char* kReportProgram = "contactid-report";

std::vector<std::string> report_arguments(const std::filesystem::path& program,
                                          const ReportRequest& r) {
  std::vector<std::string> args{program.string(), "--result", r.result, "--segmentation",
                                r.segmentation,   "--task",   r.task};
  for (const auto& input : r.inputs) {
    args.push_back("--input");
    args.push_back(input);
  }
  if (!r.truth.empty()) {
    args.push_back("--truth");
    args.push_back(r.truth);
  }
  args.push_back("--output");
  args.push_back(r.directory.string());
  return args;
}

// posix_spawn, not system(): paths with spaces or quotes need no shell quoting,
// and the child's exit code comes back unmangled.
int spawn_and_wait(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int error = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ))
    throw std::system_error(error, std::generic_category(), args[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), "waitpid");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

}  // namespace

std::string report_segmentation_path(const std::filesystem::path& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec)
    throw InputError(directory.string(), 0, "cannot create the report folder: " + ec.message());
  return (directory / "SEG.csv").string();
}

std::filesystem::path report_program_path() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(kReportProgram) : self.parent_path() / kReportProgram;
}

bool launch_report(const ReportRequest& request) {
  const std::filesystem::path program = report_program_path();
  if (access(program.c_str(), X_OK) != 0) {
    std::cerr << "contactid-estimate: the report failed: " << program.string()
              << " is not there or not executable (build the whole project, or install it); "
              << request.result << " was written\n";
    return false;
  }
  // The child writes to the same stdout: what this program printed comes first.
  std::cout.flush();
  std::cerr.flush();
  int code = 0;
  try {
    code = spawn_and_wait(report_arguments(program, request));
  } catch (const std::system_error& e) {
    std::cerr << "contactid-estimate: the report failed: cannot run " << e.what() << "; "
              << request.result << " was written\n";
    return false;
  }
  if (code != 0) {
    std::cerr << "contactid-estimate: the report failed: " << program.string() << " exited " << code
              << " (its message is above); " << request.result << " was written\n";
    return false;
  }
  return true;
}

}  // namespace contactid::app
