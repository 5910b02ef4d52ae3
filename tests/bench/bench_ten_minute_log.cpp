// Issue 5's "whole pipeline, refinement included, on a 10-minute 1 kHz log":
// contactid-estimate itself (CSV in, RESULT.json and SEG.csv out, two
// threads) on the simulator's 64 insertions at 1 kHz, 608,501 samples, with
// the example task's durations in seconds. The app runs as a child process,
// timed by the wall clock; its CPU time and peak memory come from the
// kernel's accounting of waited-for children. Arg is the number of
// insertions. One run takes about two minutes and 2 GB, so the ctest smoke
// run of the suite leaves it out; scripts/bench runs it once.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace contactid {
namespace {

namespace fs = std::filesystem;

// The example task with the settings a 1 kHz log needs (docs/segmentation.md,
// "Window in seconds"); empty when the example no longer has the lines
// replaced.
std::string task_for_1khz() {
  std::ifstream in(std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string task = text.str();
  const std::pair<const char*, const char*> settings[] = {
      {"  window: 30 ", "  window_seconds: 0.6 "},
      {"  min_segment_samples: 10 ", "  min_segment_seconds: 0.2 "},
      {"  # switch_penalty_rate: 50 ", "  switch_penalty_rate: 50 "}};
  for (const auto& [from, to] : settings) {
    const auto at = task.find(from);
    if (at == std::string::npos) return {};
    task.replace(at, std::string(from).size(), to);
  }
  return task;
}

struct ChildUsage {
  double cpu_seconds = 0.0;
  double peak_rss_mb = 0.0;
};

ChildUsage children() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; };
  return {seconds(u.ru_utime) + seconds(u.ru_stime), static_cast<double>(u.ru_maxrss) / 1024.0};
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void BM_EstimateTenMinuteLog(benchmark::State& st) {
  const fs::path dir =
      fs::temp_directory_path() / ("contactid_bench_1khz_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string bin = CONTACTID_BIN_DIR;
  const std::string task = task_for_1khz();
  if (task.empty()) {
    st.SkipWithError("examples/peg_in_hole/task.yaml lacks the lines this benchmark replaces");
    return;
  }
  std::ofstream(dir / "task.yaml") << task;
  const std::string log = (dir / "log.csv").string();
  const std::string simulate = bin +
                               "/contactid-simulate --rate 1000 --position-noise 5e-5 "
                               "--orientation-noise-deg 0.05 --seed 1 --insertions " +
                               std::to_string(st.range(0)) + " --output " + log + " --truth " +
                               (dir / "truth.json").string() + " > /dev/null";
  if (run(simulate) != 0) {
    st.SkipWithError(("failed: " + simulate).c_str());
    return;
  }
  std::size_t samples = 0;
  {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) ++samples;
    samples -= 1;  // the header
  }
  const std::string estimate = bin + "/contactid-estimate --threads 2 --task " +
                               (dir / "task.yaml").string() + " --input " + log + " --output " +
                               (dir / "result.json").string() + " --segmentation " +
                               (dir / "seg.csv").string() + " > " + (dir / "summary.txt").string();
  const ChildUsage before = children();
  double wall = 0.0;
  for (auto _ : st) {
    const auto start = std::chrono::steady_clock::now();
    const int code = run(estimate);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    st.SetIterationTime(wall);
    if (code != 0) {
      st.SkipWithError(("exit " + std::to_string(code) + ": " + estimate).c_str());
      break;
    }
  }
  const ChildUsage after = children();
  st.counters["samples"] = static_cast<double>(samples);
  st.counters["wall_s"] = wall;
  st.counters["child_cpu_s"] =
      (after.cpu_seconds - before.cpu_seconds) /
      static_cast<double>(std::max<benchmark::IterationCount>(st.iterations(), 1));
  // The largest child's high-water mark: the estimator's (the simulator's is smaller).
  st.counters["peak_rss_MB"] = after.peak_rss_mb;
  std::error_code ignored;
  fs::remove_all(dir, ignored);
}
BENCHMARK(BM_EstimateTenMinuteLog)
    ->Arg(64)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace contactid
