#include "contactid/task/sample_durations.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "contactid/errors.hpp"

namespace contactid {
namespace {

constexpr double kRateTolerance = 0.05;

std::size_t samples_in(double seconds, double period, std::size_t at_least) {
  const double count = std::round(seconds / period);
  return std::max(at_least, static_cast<std::size_t>(count));
}

}  // namespace

namespace {

template <class Samples>
std::optional<double> median_step_of(const Samples& samples) {
  if (samples.size() < 2) return std::nullopt;
  std::vector<double> steps;
  steps.reserve(samples.size() - 1);
  for (std::size_t i = 1; i < samples.size(); ++i) steps.push_back(samples[i].t - samples[i - 1].t);
  auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  return *mid;
}

}  // namespace

std::optional<double> median_step(const Trajectory& input) { return median_step_of(input.samples); }

std::optional<double> median_step(std::span<const PoseMatrix> poses) {
  return median_step_of(poses);
}

double common_sample_period(const std::vector<Trajectory>& inputs) {
  std::optional<double> period;
  const Trajectory* first = nullptr;
  for (const auto& input : inputs) {
    const auto step = median_step(input);
    if (!step) continue;
    if (!period) {
      period = step;
      first = &input;
      continue;
    }
    if (std::abs(*step - *period) > kRateTolerance * *period) {
      std::ostringstream reason;
      reason << "recorded every " << *step << " s, but " << first->source << " every " << *period
             << " s: a duration in seconds (segmentation.window_seconds, min_segment_seconds, "
                "window_stride_seconds) "
                "needs inputs of one rate; give the window in samples instead";
      throw InputError(input.source, 0, reason.str());
    }
  }
  if (!period || !(*period > 0.0))
    throw InputError(inputs.empty() ? "" : inputs.front().source, 0,
                     "too few samples to tell the sampling rate");
  return *period;
}

SegmentationSettings at_sample_period(const SegmentationSettings& settings, double period) {
  SegmentationSettings out = settings;
  if (settings.window_seconds) out.window = samples_in(*settings.window_seconds, period, 2);
  if (settings.min_segment_seconds)
    out.min_segment_samples = samples_in(*settings.min_segment_seconds, period, 1);
  if (settings.window_stride_seconds)
    out.window_stride = samples_in(*settings.window_stride_seconds, period, 1);
  if (settings.switch_penalty_rate)
    out.switch_penalty =
        settings.switch_penalty * std::sqrt(1.0 / (period * *settings.switch_penalty_rate));
  return out;
}

bool needs_sample_period(const SegmentationSettings& settings) {
  return settings.window_seconds || settings.min_segment_seconds ||
         settings.window_stride_seconds || settings.switch_penalty_rate;
}

std::size_t window_stride_of(const SegmentationSettings& settings) {
  // A stride beyond the window would leave samples that no window sees.
  if (settings.window_stride)
    return std::clamp<std::size_t>(*settings.window_stride, 1,
                                   std::max<std::size_t>(1, settings.window));
  const double per_paper_window =
      static_cast<double>(settings.window) / static_cast<double>(kPaperWindowSamples);
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::round(per_paper_window)));
}

std::string describe_durations(const SegmentationSettings& resolved, double period) {
  std::ostringstream text;
  text << "sampled every " << period << " s: window " << resolved.window
       << " samples, segments of at least " << resolved.min_segment_samples
       << " samples, window fits every " << window_stride_of(resolved) << " samples";
  if (resolved.switch_penalty_rate)
    text << ", switch penalty " << resolved.switch_penalty << " (set for "
         << *resolved.switch_penalty_rate << " Hz)";
  return text.str();
}

std::optional<std::string> short_window_warning(const SegmentationSettings& settings,
                                                const Trajectory& input) {
  const auto step = median_step(input);
  if (!step) return std::nullopt;
  const double span = static_cast<double>(settings.window) * *step;
  if (span >= kShortestUsefulWindow) return std::nullopt;
  std::ostringstream text;
  text << input.source << ": the segmentation window of " << settings.window << " samples spans "
       << span << " s at this rate (one sample every " << *step << " s); windows shorter than "
       << kShortestUsefulWindow
       << " s see noise, not motion, and the segmentation fails. Give the window in seconds "
          "(segmentation.window_seconds, e.g. 0.6, the paper's 30 samples at 50 Hz)";
  return text.str();
}

}  // namespace contactid
