// Durations of the segmentation settings given in seconds, turned into
// sample counts at the inputs' rate, so that one task file serves logs
// recorded at 50 Hz and at 1 kHz (docs/segmentation.md, "Window in seconds").
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "contactid/pose.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid {

/// The median step of t, in seconds: the recording period, unaffected by
/// gaps and by jitter. nullopt for fewer than 2 samples.
std::optional<double> median_step(const Trajectory& input);
std::optional<double> median_step(std::span<const PoseMatrix> poses);

/// The one sampling period of several inputs (trials of one task). Throws
/// InputError naming both inputs when two periods differ by more than 5%:
/// a window in seconds would then be a different number of samples in each,
/// and the engines take one number; and when no input has 2 samples.
double common_sample_period(const std::vector<Trajectory>& inputs);

/// `settings` with window, min_segment_samples and window_stride taken from
/// window_seconds, min_segment_seconds and window_stride_seconds where those
/// are given, rounded to the nearest count (at least 2 samples per window, 1
/// per segment and per stride).
/// The switch penalty is scaled by sqrt(1 / (period switch_penalty_rate))
/// when switch_penalty_rate is given.
SegmentationSettings at_sample_period(const SegmentationSettings& settings, double period);

/// True when `settings` hold anything at_sample_period resolves.
bool needs_sample_period(const SegmentationSettings& settings);

/// The paper's window (30 samples at 50 Hz), which is fitted at every start.
inline constexpr std::size_t kPaperWindowSamples = 30;

/// The likelihood method's window stride in samples: window_stride when
/// given (at most the window), else max(1, round(window / kPaperWindowSamples)), so that a window
/// of any length is fitted about 30 times per window span (stride 1 for the
/// paper's window, 20 for 0.6 s at 1 kHz; docs/segmentation.md, "Window stride").
std::size_t window_stride_of(const SegmentationSettings& settings);

/// "sampled every P s: window W samples, segments of at least M samples,
/// window fits every S samples": what at_sample_period made of the
/// durations, for the console.
std::string describe_durations(const SegmentationSettings& resolved, double period);

/// Windows spanning less than this see noise rather than motion: the paper's
/// 30 samples span 0.6 s at 50 Hz; the same 30 samples at 500 Hz (0.06 s)
/// segmented the default simulated insertion into garbage (docs/segmentation.md).
inline constexpr double kShortestUsefulWindow = 0.2;  // seconds

/// A warning naming `input` when the segmentation window spans less than
/// kShortestUsefulWindow at its rate, else nullopt.
std::optional<std::string> short_window_warning(const SegmentationSettings& settings,
                                                const Trajectory& input);

}  // namespace contactid
