#include "contactid/app/outlier_report.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <ostream>

#include "contactid/task/sample_durations.hpp"
#include "json_number.hpp"

namespace contactid::app {
namespace {

// Beyond this share of flagged samples the data are not glitching: the
// noise model is too small or the motion is not smooth at this sample rate.
constexpr double kSuspiciousShare = 0.05;
constexpr std::size_t kLinesNamed = 5;
constexpr double kGapFactor = 3.0;  // a step this many median steps long is a gap

}  // namespace

OutlierScreen screen_inputs(const TaskConfig& task, const std::vector<Trajectory>& inputs,
                            std::vector<std::vector<PoseMatrix>>& poses, std::ostream& warnings,
                            unsigned threads) {
  std::optional<PoseNoise> configured;
  if (task.noise) configured = PoseNoise{task.noise->position_std, task.noise->orientation_std, 0};
  const OutlierScreen screen =
      screen_pose_outliers(poses, configured, task.estimation.outlier_threshold, threads);
  if (screen.outliers.empty()) return screen;
  warnings << "warning: " << screen.outliers.size() << " of " << screen.samples
           << " samples are outliers (further than " << screen.threshold
           << " noise stds from the smooth motion through their neighbours) and give no "
              "constraint rows:";
  for (std::size_t i = 0; i < screen.outliers.size() && i < kLinesNamed; ++i) {
    const PoseOutlier& o = screen.outliers[i];
    warnings << ' ' << inputs[o.input].source << ':' << inputs[o.input].samples[o.sample].line;
  }
  if (screen.outliers.size() > kLinesNamed) warnings << " ...";
  warnings << " (all in RESULT.json \"outliers\")\n";
  if (static_cast<double>(screen.outliers.size()) >
      kSuspiciousShare * static_cast<double>(screen.samples))
    warnings << "warning: that many outliers suggests the noise model ("
             << (screen.noise_estimated ? "estimated from the data" : "from the task config")
             << ") is too small for this motion at this sample rate; check noise: in the task "
                "config, or set estimation.outlier_threshold: 0 to turn the screening off\n";
  return screen;
}

nlohmann::json outliers_json(const OutlierScreen& screen, const std::vector<Trajectory>& inputs) {
  nlohmann::json samples = nlohmann::json::array();
  for (const PoseOutlier& o : screen.outliers) {
    const PoseSample& s = inputs[o.input].samples[o.sample];
    samples.push_back({{"input", o.input},
                       {"sample", o.sample},
                       {"line", s.line},
                       {"t", json_number(s.t)},
                       {"distance", json_number(o.distance)}});
  }
  return {{"threshold", json_number(screen.threshold)},
          {"screened_samples", screen.samples},
          {"count", screen.outliers.size()},
          {"noise",
           {{"position_std", json_number(screen.noise.position_std)},
            {"orientation_std", json_number(screen.noise.orientation_std)},
            {"estimated", screen.noise_estimated}}},
          {"samples", samples}};
}

nlohmann::json time_gaps_json(const std::vector<Trajectory>& inputs, std::ostream& warnings) {
  nlohmann::json gaps = nlohmann::json::array();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const auto& samples = inputs[k].samples;
    if (samples.size() < 3) continue;
    const double median = *median_step(inputs[k]);
    for (std::size_t i = 1; i < samples.size(); ++i) {
      const double step = samples[i].t - samples[i - 1].t;
      if (!(step > kGapFactor * median)) continue;
      gaps.push_back({{"input", k},
                      {"line", samples[i].line},
                      {"t_before", json_number(samples[i - 1].t)},
                      {"t_after", json_number(samples[i].t)},
                      {"seconds", json_number(step)}});
      warnings << "warning: " << inputs[k].source << ':' << samples[i].line << ": a gap of " << step
               << " s before this sample (the median step is " << median
               << " s); windows span it\n";
    }
  }
  return gaps;
}

}  // namespace contactid::app
