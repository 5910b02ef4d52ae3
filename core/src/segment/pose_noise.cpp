#include "contactid/segment/pose_noise.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "contactid/parallel/ordered_sum.hpp"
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
    using Error = std::optional<segment_detail::PredictionError>;
    ordered_sum<Error>(
        poses.size(), threads,
        [&](std::size_t c) {
          return poses[c].excluded ? Error()
                                   : segment_detail::prediction_error(
                                         poses, c, segment_detail::Neighbours::symmetric);
        },
        [&](const Error& e) {
          if (!e) return;
          for (int a = 0; a < 3; ++a) {
            position_errors.push_back(std::abs(e->position(a)));
            orientation_errors.push_back(std::abs(e->orientation(a)));
          }
          ++noise.samples;
        },
        kOrderedBatch, segment_detail::kPredictionsPerChunk);
  }
  noise.position_std = robust_std(position_errors);
  noise.orientation_std = robust_std(orientation_errors);
  return noise;
}

}  // namespace contactid
