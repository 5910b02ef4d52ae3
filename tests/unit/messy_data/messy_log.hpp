// Messy pose logs made from a clean simulated one: each helper breaks the
// log in one way, as a recorder, a converter or a truncated copy would.
#pragma once

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <vector>

#include "cli_run.hpp"
#include "contactid/io/pose_io.hpp"

namespace contactid::test {

inline const fs::path kSimulateExe = CONTACTID_SIMULATE_EXE;

/// 1-based line of sample i in a CSV written by write_pose_csv (header: line 1).
inline std::size_t csv_line_of(std::size_t sample) { return sample + 2; }

struct SimulatedLog {
  fs::path poses;  ///< labelled pose CSV
  fs::path truth;  ///< truth JSON
};

/// A noisy three-insertion log (the README's tour settings) with its truth,
/// simulated once per seed and test process.
inline SimulatedLog simulated_log(int seed = 1) {
  const fs::path dir = fs::temp_directory_path() / "contactid_messy_data" /
                       ("sim_" + std::to_string(::getpid()) + "_" + std::to_string(seed));
  const SimulatedLog log{dir / "poses.csv", dir / "truth.json"};
  if (fs::exists(log.truth)) return log;
  fs::create_directories(dir);
  const CommandRun run = run_command(
      kSimulateExe.string() + " --output " + quoted(log.poses) + " --truth " + quoted(log.truth) +
          " --position-noise 0.00005 --orientation-noise-deg 0.05 --insertions 3"
          " --seed " +
          std::to_string(seed),
      dir / "simulate.log");
  EXPECT_EQ(run.code, 0) << run.output;
  return log;
}

inline Trajectory read_log(const fs::path& path) { return io::read_pose_file(path); }

inline std::string csv_text(const Trajectory& trajectory) {
  std::ostringstream out;
  io::write_pose_csv(out, trajectory);
  return out.str();
}

/// Index of the sample in the middle of the first run of `label`.
inline std::size_t middle_of_first(const Trajectory& trajectory, const std::string& label) {
  std::size_t begin = 0;
  while (begin < trajectory.size() && trajectory.labels[begin] != label) ++begin;
  std::size_t end = begin;
  while (end < trajectory.size() && trajectory.labels[end] == label) ++end;
  EXPECT_LT(begin, end) << "no sample labelled " << label;
  return (begin + end) / 2;
}

/// Moves round(fraction * samples) random samples by `jump` metres in a
/// random direction (a tracker's glitches); returns their indices.
inline std::vector<std::size_t> add_position_jumps(Trajectory& trajectory, double fraction,
                                                   double jump, unsigned seed) {
  std::mt19937 random(seed);
  std::vector<std::size_t> all(trajectory.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::shuffle(all.begin(), all.end(), random);
  all.resize(static_cast<std::size_t>(std::lround(fraction * static_cast<double>(all.size()))));
  std::normal_distribution<double> gauss;
  for (std::size_t i : all) {
    Eigen::Vector3d d(gauss(random), gauss(random), gauss(random));
    d *= jump / d.norm();
    for (int k = 0; k < 3; ++k) trajectory.samples[i].p[k] += d[k];
  }
  return all;
}

/// Replaces the text of CSV line `line` (1-based) by `replacement`.
inline std::string replace_line(const std::string& text, std::size_t line,
                                const std::string& replacement) {
  std::size_t begin = 0;
  for (std::size_t i = 1; i < line; ++i) begin = text.find('\n', begin) + 1;
  const std::size_t end = text.find('\n', begin);
  return text.substr(0, begin) + replacement + text.substr(end);
}

/// The estimates of a RESULT.json: value and std by parameter name.
struct Estimate {
  double value;
  double std;
};
/// RESULT.json's `parameters` (the run's answer: refined where refined), or
/// its `two_pass_parameters` when `two_pass` and present.
inline std::map<std::string, Estimate> read_estimates(const fs::path& result,
                                                      bool two_pass = false) {
  const auto json = nlohmann::json::parse(read_text(result));
  std::map<std::string, Estimate> out;
  const char* key =
      two_pass && json.contains("two_pass_parameters") ? "two_pass_parameters" : "parameters";
  for (const auto& [name, p] : json.at(key).items())
    out[name] = Estimate{p.at("value").get<double>(), p.at("std").get<double>()};
  return out;
}

/// The true value of each parameter in a truth JSON of contactid-simulate.
inline std::map<std::string, double> read_truth(const fs::path& truth) {
  const auto json = nlohmann::json::parse(read_text(truth));
  std::map<std::string, double> out;
  const auto& values = json.contains("parameters") ? json.at("parameters") : json;
  for (const auto& [name, v] : values.items())
    if (v.is_number()) out[name] = v.get<double>();
  return out;
}

}  // namespace contactid::test
