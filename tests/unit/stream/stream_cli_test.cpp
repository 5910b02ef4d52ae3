// contactid-estimate --stream end to end: JSON lines from a pipe, the same
// as from a file; bad lines named by <stdin>:LINE; SIGINT ends with the
// final line; a prior from an offline run makes the posterior pick the
// labelled state.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "contactid/io/pose_io.hpp"
#include "contactid/sim/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const std::string kExe = CONTACTID_ESTIMATE_EXE;
const std::string kTask = std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml";

fs::path test_dir() {
  const fs::path dir = fs::temp_directory_path() / "contactid_stream_cli_test" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  return dir;
}
std::string tmp(const std::string& name) { return (test_dir() / name).string(); }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliRun {
  int code;
  std::string out, err;
};

CliRun shell(const std::string& command) {
  const std::string out = tmp("out.txt"), err = tmp("err.txt");
  const int status = std::system((command + " > " + out + " 2> " + err).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(json::parse(line));
  return out;
}

std::string write_simulation(const contactid::sim::SimConfig& config, const std::string& name) {
  const auto sim = contactid::sim::simulate(config);
  const std::string path = tmp(name);
  std::ofstream out(path);
  contactid::io::write_pose_csv(out, sim.trajectory);
  return path;
}

contactid::sim::SimConfig noisy(std::uint64_t seed) {
  contactid::sim::SimConfig c;
  c.position_noise = 5e-5;
  c.orientation_noise = 0.05 * contactid::sim::kDeg;
  c.seed = seed;
  return c;
}

// The estimator as a child with pipes on stdin and stdout.
struct Child {
  pid_t pid = -1;
  int in = -1, out = -1;

  explicit Child(const std::vector<std::string>& args) {
    int to_child[2], from_child[2];
    EXPECT_EQ(pipe(to_child), 0);
    EXPECT_EQ(pipe(from_child), 0);
    pid = fork();
    if (pid == 0) {
      dup2(to_child[0], 0);
      dup2(from_child[1], 1);
      close(to_child[1]);
      close(from_child[0]);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(kExe.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(kExe.c_str(), argv.data());
      _exit(127);
    }
    close(to_child[0]);
    close(from_child[1]);
    in = to_child[1];
    out = from_child[0];
  }
  void write_all(std::string_view text) const {
    while (!text.empty()) {
      const ssize_t n = ::write(in, text.data(), text.size());
      ASSERT_GT(n, 0);
      text.remove_prefix(static_cast<std::size_t>(n));
    }
  }
  // Reads stdout until `lines` complete lines have come (or the end).
  std::string read_lines(std::size_t lines, std::string& buffer) const {
    char chunk[4096];
    while (static_cast<std::size_t>(std::count(buffer.begin(), buffer.end(), '\n')) < lines) {
      const ssize_t n = ::read(out, chunk, sizeof chunk);
      if (n <= 0) break;
      buffer.append(chunk, static_cast<std::size_t>(n));
    }
    return buffer;
  }
  std::string read_to_end(std::string& buffer) const {
    char chunk[4096];
    for (;;) {
      const ssize_t n = ::read(out, chunk, sizeof chunk);
      if (n <= 0) break;
      buffer.append(chunk, static_cast<std::size_t>(n));
    }
    return buffer;
  }
  int wait_exit() {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

TEST(StreamCli, PipedRunEqualsTheRunOnAFile) {
  const std::string csv = write_simulation(noisy(2), "poses.csv");
  const std::string args = " --stream --task " + kTask;
  const CliRun file = shell(kExe + args + " --input " + csv);
  ASSERT_EQ(file.code, 0) << file.err;
  const CliRun piped = shell("cat " + csv + " | " + kExe + args);
  ASSERT_EQ(piped.code, 0) << piped.err;
  const CliRun redirected = shell(kExe + args + " < " + csv);
  EXPECT_EQ(piped.out, file.out);
  EXPECT_EQ(redirected.out, file.out);

  // Written in pieces of random size with pauses between them: lines cut
  // anywhere arrive whole.
  Child child({"--stream", "--task", kTask});
  const std::string text = slurp(csv);
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::size_t> piece(1, 3000);
  std::string got;
  std::thread reader([&] { child.read_to_end(got); });
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t n = std::min(piece(rng), text.size() - pos);
    child.write_all(std::string_view(text).substr(pos, n));
    pos += n;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  close(child.in);
  reader.join();
  EXPECT_EQ(child.wait_exit(), 0);
  EXPECT_EQ(got, file.out);

  const auto lines = json_lines(file.out);
  const auto poses = contactid::io::read_pose_file(csv);
  ASSERT_EQ(lines.size(), poses.size() + 1);  // one per sample, then the final line
  EXPECT_EQ(lines.back()["final"], true);
  EXPECT_EQ(lines.back()["reason"], "end of input");
  for (const char* key : {"t", "line", "sample", "state", "posterior", "parameters"})
    EXPECT_TRUE(lines[150].contains(key)) << key;
  EXPECT_EQ(lines[0]["warming_up"], true);
  EXPECT_FALSE(lines[150].contains("warming_up"));
}

// Without a prior the estimates are off by many std on noisy data
// (docs/streaming.md): none is printed, and the output says why.
TEST(StreamCli, WithoutAPriorTheEstimatesAreWithheld) {
  const std::string csv = write_simulation(noisy(2), "poses.csv");
  const CliRun r = shell(kExe + " --stream --task " + kTask + " < " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: no --prior: states and posteriors only"), std::string::npos)
      << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_GT(lines.size(), 150u);
  EXPECT_TRUE(lines[150]["parameters"].empty()) << lines[150];
  const auto& final_line = lines.back();
  EXPECT_TRUE(final_line["parameters"].empty()) << final_line;
  EXPECT_NE(final_line.value("parameters_withheld", "").find("no --prior"), std::string::npos);
  for (const auto& [name, state] : final_line["states"].items())
    EXPECT_FALSE(state.contains("unknowns")) << name;
}

TEST(StreamCli, EveryNthSample) {
  const std::string csv = write_simulation(noisy(2), "poses.csv");
  const CliRun r = shell(kExe + " --stream --every 10 --task " + kTask + " < " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = json_lines(r.out);
  const auto poses = contactid::io::read_pose_file(csv);
  ASSERT_EQ(lines.size(), (poses.size() + 9) / 10 + 1);
  EXPECT_EQ(lines[1]["sample"], 10);
  EXPECT_EQ(lines.back()["samples"], poses.size());
}

TEST(StreamCli, BadLinesNameStdinTheLineAndTheReason) {
  const std::string header = "t,px,py,pz,qw,qx,qy,qz\n";
  const std::string good = "0.0,0,0,0.1,1,0,0,0\n0.02,0,0,0.1,1,0,0,0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0.04,nan,0,0.1,1,0,0,0\n", "<stdin>:4:"}, {"0.04,0,0,0.1,0.5,0,0,0\n", "<stdin>:4:"},
      {"0.01,0,0,0.1,1,0,0,0\n", "<stdin>:4:"},   {"0.04,0,0,0.1,1,0,0\n", "<stdin>:4:"},
      {"0.04,0,0,abc,1,0,0,0\n", "<stdin>:4:"},
  };
  const std::vector<std::string> reasons = {"px", "quaternion", "t", "fields", "pz"};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    std::ofstream(tmp("bad.csv")) << header << good << cases[k].first << "0.06,0,0,0.1,1,0,0,0\n";
    const CliRun r = shell(kExe + " --stream --task " + kTask + " < " + tmp("bad.csv"));
    EXPECT_EQ(r.code, 3) << cases[k].first << r.err;
    EXPECT_NE(r.err.find(cases[k].second), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(reasons[k]), std::string::npos) << r.err;
  }
  // Nothing at all, or only a header: the file reader's messages.
  std::ofstream(tmp("empty.csv")) << "";
  CliRun r = shell(kExe + " --stream --task " + kTask + " < " + tmp("empty.csv"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("<stdin>: no pose samples"), std::string::npos) << r.err;
  std::ofstream(tmp("header.csv")) << header;
  r = shell(kExe + " --stream --task " + kTask + " < " + tmp("header.csv"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("only a header"), std::string::npos) << r.err;
}

TEST(StreamCli, UsageErrors) {
  EXPECT_EQ(shell(kExe + " --stream").code, 2);
  EXPECT_EQ(shell(kExe + " --task " + kTask + " --input x.csv --output r.json --every 3").code, 2);
  EXPECT_EQ(shell(kExe + " --stream --task " + kTask + " --every 0").code, 2);
  EXPECT_EQ(shell(kExe + " --stream --task " + kTask + " --output r.json").code, 2);
  const CliRun seg = shell(kExe + " --stream --task " + kTask + " --segmentation s.csv");
  EXPECT_EQ(seg.code, 2);
  EXPECT_NE(seg.err.find("--segmentation and --report apply to file input only"), std::string::npos)
      << seg.err;
}

TEST(StreamCli, SigintEndsWithTheFinalLineAndExitZero) {
  const std::string csv = write_simulation(noisy(3), "poses.csv");
  std::istringstream text(slurp(csv));
  std::string line, sent;
  for (int i = 0; i < 151 && std::getline(text, line); ++i) sent += line + "\n";  // header + 150
  Child child({"--stream", "--task", kTask});
  child.write_all(sent);
  std::string got;
  child.read_lines(150, got);  // every sample answered: the estimator now waits for input
  ASSERT_EQ(kill(child.pid, SIGINT), 0);
  child.read_to_end(got);
  EXPECT_EQ(child.wait_exit(), 0);
  close(child.in);
  const auto lines = json_lines(got);
  ASSERT_EQ(lines.size(), 151u);
  EXPECT_EQ(lines.back()["final"], true);
  EXPECT_EQ(lines.back()["reason"], "interrupted");
  EXPECT_EQ(lines.back()["samples"], 150);
  EXPECT_TRUE(lines.back()["noise"].is_object());
}

TEST(StreamCli, WithAnOfflinePriorThePosteriorPicksTheLabelledState) {
  const std::string csv = write_simulation(noisy(6), "poses.csv");
  const CliRun offline =
      shell(kExe + " --task " + kTask + " --input " + csv + " --output " + tmp("R.json"));
  ASSERT_EQ(offline.code, 0) << offline.err;
  const CliRun r =
      shell(kExe + " --stream --task " + kTask + " --prior " + tmp("R.json") + " < " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = json_lines(r.out);
  const auto poses = contactid::io::read_pose_file(csv);
  ASSERT_EQ(lines.size(), poses.size() + 1);
  // The causal lag at each true boundary (the switch penalty must be paid
  // out of the new state's evidence, docs/streaming.md; measured on this
  // log: 81, 28, 36 and 8 samples), and past it, contact samples more than
  // 85 samples after a boundary: the posterior's largest entry is the
  // labelled state.
  std::size_t since_boundary = 0, judged = 0, right = 0, worst_lag = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string& label = poses.labels[i];
    if (i > 0 && label != poses.labels[i - 1]) {
      std::size_t lag = 0;
      while (i + lag < poses.size() && lines[i + lag]["state"] != label) ++lag;
      worst_lag = std::max(worst_lag, lag);
    }
    since_boundary = i > 0 && label != poses.labels[i - 1] ? 0 : since_boundary + 1;
    const json& p = lines[i]["posterior"];
    std::string best;
    for (auto it = p.begin(); it != p.end(); ++it)
      if (best.empty() || it.value().get<double>() > p[best].get<double>()) best = it.key();
    EXPECT_EQ(lines[i]["state"], best);
    if (label == "free" || since_boundary <= 85 || lines[i].contains("warming_up")) continue;
    ++judged;
    right += best == label;
  }
  std::cout << "worst lag " << worst_lag << "; " << right << " of " << judged
            << " contact samples more than 85 after a boundary right\n";
  EXPECT_LE(worst_lag, 90u);
  ASSERT_GT(judged, 100u);
  EXPECT_EQ(right, judged);
  // The final estimates: the prior updated, every parameter reported.
  const json& final_line = lines.back();
  std::ifstream in(tmp("R.json"));
  const json result = json::parse(in);
  for (const char* name : {"peg_radius", "peg_length", "surface_height"})
    EXPECT_TRUE(final_line["parameters"].contains(name)) << name;
  // The prior the stream holds is the offline answer (the joint refinement's
  // values): the stream's rows can only tighten it.
  const json& seeded = result["parameters"];
  for (const auto& [name, streamed] : final_line["parameters"].items()) {
    ASSERT_TRUE(seeded.contains(name)) << name;
    const json& entry = seeded[name];
    const double prior_std = entry["std"].get<double>();
    EXPECT_LE(streamed["std"].get<double>(), prior_std * (1 + 1e-9)) << name;
    EXPECT_NEAR(streamed["value"].get<double>(), entry["value"].get<double>(), 3 * prior_std)
        << name;
  }
}

// The task file with its window and shortest segment in seconds.
std::string task_in_seconds(const std::string& window_seconds) {
  std::string yaml = slurp(kTask);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"  window: 30", "  window_seconds: " + window_seconds},
        {"  min_segment_samples: 10", "  min_segment_seconds: 0.2"}}) {
    const auto at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) yaml.replace(at, from.size(), to);
  }
  const std::string path = tmp("task_seconds.yaml");
  std::ofstream(path) << yaml;
  return path;
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

// As file mode warns (EstimateCli.AWindowOfAFewMillisecondsIsWarnedAbout):
// the example at ten times its rate makes the task's 30 samples 0.06 s.
TEST(StreamCli, AWindowOfAFewMillisecondsIsWarnedAboutOnce) {
  const std::string example = std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole";
  auto log = contactid::io::read_pose_file(example + "/insertion.csv");
  for (auto& s : log.samples) s.t /= 10.0;
  const std::string fast = tmp("fast.csv");
  {
    std::ofstream out(fast);
    contactid::io::write_pose_csv(out, log);
  }
  const std::string warning = ": the segmentation window of 30 samples spans 0.06 s at this rate";
  const CliRun file = shell(kExe + " --stream --task " + kTask + " --input " + fast);
  ASSERT_EQ(file.code, 0) << file.err;
  EXPECT_EQ(occurrences(file.err, "warning: " + fast + warning), 1u) << file.err;
  EXPECT_EQ(occurrences(file.err, "the segmentation window of"), 1u) << file.err;
  const CliRun piped = shell(kExe + " --stream --task " + kTask + " < " + fast);
  ASSERT_EQ(piped.code, 0) << piped.err;
  EXPECT_EQ(occurrences(piped.err, "warning: <stdin>" + warning), 1u) << piped.err;
  // The warning changes nothing else.
  EXPECT_EQ(piped.out, file.out);

  // At the example's own 50 Hz the 30 samples span 0.6 s.
  const CliRun paper =
      shell(kExe + " --stream --task " + kTask + " --input " + example + "/insertion.csv");
  ASSERT_EQ(paper.code, 0) << paper.err;
  EXPECT_EQ(paper.err.find("the segmentation window of"), std::string::npos) << paper.err;
}

TEST(StreamCli, AShortWindowInSecondsIsWarnedAboutOnceTheRateIsKnown) {
  const std::string example = std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole";
  // 0.1 s at 50 Hz: 5 samples.
  const CliRun short_window = shell(kExe + " --stream --task " + task_in_seconds("0.1") + " < " +
                                    example + "/insertion.csv");
  ASSERT_EQ(short_window.code, 0) << short_window.err;
  EXPECT_EQ(occurrences(short_window.err,
                        "warning: <stdin>: the segmentation window of 5 samples spans 0.1 s"),
            1u)
      << short_window.err;
  const CliRun paper = shell(kExe + " --stream --task " + task_in_seconds("0.6") + " < " + example +
                             "/insertion.csv");
  ASSERT_EQ(paper.code, 0) << paper.err;
  EXPECT_EQ(paper.err.find("the segmentation window of"), std::string::npos) << paper.err;
}

}  // namespace
