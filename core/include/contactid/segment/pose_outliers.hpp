// Screening the pose stream for outliers (tracker glitches, dropped bits):
// samples that no smooth motion through their neighbours explains. They are
// found before any contact model is consulted, so no model can explain a
// glitch away, and they are kept in the stream (segments and SEG.csv stay
// complete) but marked PoseMatrix::excluded, so that they give no rows.
#pragma once

#include <optional>
#include <vector>

#include "contactid/segment/pose_noise.hpp"

namespace contactid {

struct PoseOutlier {
  std::size_t input = 0;
  std::size_t sample = 0;
  /// Mahalanobis distance of the pose from its leave-one-out prediction, in
  /// noise stds, position and orientation together (6 degrees of freedom).
  double distance = 0.0;
};

struct OutlierScreen {
  double threshold = 0.0;  ///< 0: no screening was done
  PoseNoise noise;         ///< the noise the distances are measured in
  bool noise_estimated = false;
  std::vector<PoseOutlier> outliers;  ///< by input, then sample
  std::size_t samples = 0;            ///< samples screened, all inputs
};

/// Flags as excluded every sample whose distance exceeds `threshold` from
/// each of three predictions: the cubic through its 8 nearest usable
/// neighbours, and the quadratic through the 6 before it, and through the 6
/// after it (a contact that stops or turns the tool changes its velocity at
/// one sample: one side still predicts that sample, while neither predicts a
/// glitch). A glitch also pulls its neighbours' predictions, so a sample is
/// flagged only if it stays beyond the threshold with the other candidates
/// within 12 samples left out; rounds repeat with the flagged samples left
/// out until none is added. The noise is `configured`, or
/// estimated (estimate_pose_noise) again after every round, without the
/// samples flagged so far. For clean data with the right noise, a threshold
/// of 8 flags a sample with probability about 1e-11 (chi-square, 6 dof).
/// threshold = 0 flags nothing. Inputs too short to predict are left alone.
/// The samples are judged on `threads` threads (0: every core), with the
/// same result for any number.
OutlierScreen screen_pose_outliers(std::vector<std::vector<PoseMatrix>>& inputs,
                                   const std::optional<PoseNoise>& configured, double threshold,
                                   unsigned threads = 1);

}  // namespace contactid
