#include "contactid/segment/pose_noise.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "contactid/parallel/parallel_for.hpp"
#include "pose_prediction.hpp"

namespace contactid {
namespace {

double robust_std(std::vector<double>& scaled_abs_errors) {
  if (scaled_abs_errors.empty()) return 0.0;
  auto mid = scaled_abs_errors.begin() + static_cast<std::ptrdiff_t>(scaled_abs_errors.size() / 2);
  std::nth_element(scaled_abs_errors.begin(), mid, scaled_abs_errors.end());
  return 1.4826 * *mid;
}

}  // namespace

PoseNoise estimate_pose_noise(std::span<const std::vector<PoseMatrix>> inputs, unsigned threads) {
  std::vector<double> position_errors, orientation_errors;
  PoseNoise noise;
  for (const auto& poses : inputs) {
    std::vector<std::optional<segment_detail::PredictionError>> errors(poses.size());
    parallel_for_chunks(poses.size(), segment_detail::kPredictionsPerChunk, threads,
                        [&](std::size_t begin, std::size_t end) {
                          for (std::size_t c = begin; c < end; ++c)
                            if (!poses[c].excluded)
                              errors[c] = segment_detail::prediction_error(
                                  poses, c, segment_detail::Neighbours::symmetric);
                        });
    for (const auto& e : errors) {
      if (!e) continue;
      for (int a = 0; a < 3; ++a) {
        position_errors.push_back(std::abs(e->position(a)));
        orientation_errors.push_back(std::abs(e->orientation(a)));
      }
      ++noise.samples;
    }
  }
  noise.position_std = robust_std(position_errors);
  noise.orientation_std = robust_std(orientation_errors);
  return noise;
}

}  // namespace contactid
