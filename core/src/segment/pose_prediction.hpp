// Leave-one-out prediction of a pose from its neighbours: the common ground
// of the noise estimate and the outlier screening. Private to the segment
// module.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "contactid/pose.hpp"

namespace contactid::segment_detail {

/// A sample's deviation from the cubic in time through its neighbours,
/// scaled to the variance of one pose's noise (the prediction's own noise is
/// divided out), so that for a smooth motion each component has the std of
/// the pose noise.
struct PredictionError {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     ///< m
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();  ///< rad, rotation vector
};

/// Which neighbours a prediction may use.
enum class Neighbours {
  /// 4 on each side: unbiased for any smooth motion; none at the ends.
  symmetric,
  /// 8 in all, taken from the other side where one side has too few, so that
  /// the first and last samples are predicted too.
  any_side,
  /// The 6 nearest before (after) it only, by a quadratic: a motion that
  /// changes speed at the sample (a contact made) is still predicted by one
  /// of the two sides, a glitch by neither.
  before,
  after,
};

/// Predictions per piece of work where a log's samples are predicted on
/// several threads: a prediction is a few microseconds, a thread's start
/// some tens.
constexpr std::size_t kPredictionsPerChunk = 512;

/// The error of sample `centre` of `poses`, from neighbours that are not
/// excluded and lie within 12 samples; none when too few qualify.
std::optional<PredictionError> prediction_error(const std::vector<PoseMatrix>& poses,
                                                std::size_t centre, Neighbours neighbours);

}  // namespace contactid::segment_detail
