// The pose noise model: independent Gaussian noise on every sample, isotropic
// in position (metres, per axis) and in orientation (radians, per axis of the
// rotation vector). It turns a contact's residual into a number of standard
// deviations, which is what the segmentation tests (DESIGN.md section 4).
#pragma once

#include <span>
#include <vector>

#include "contactid/pose.hpp"

namespace contactid {

struct PoseNoise {
  double position_std = 0.0;     ///< m
  double orientation_std = 0.0;  ///< rad
  std::size_t samples = 0;       ///< samples the estimate used (0: configured)
};

/// Estimates the noise from the poses alone. Every sample is predicted from
/// its 4 neighbours on each side by a cubic in time that leaves it out (the
/// motion is smooth on that scale; the noise is not), and the robust scale
/// (1.4826 x median absolute deviation) of the prediction errors, corrected
/// for the prediction's own variance, is the std. Orientation errors are
/// rotation vectors relative to the sample's own orientation. Excluded
/// samples (PoseMatrix::excluded) are neither judged nor used as neighbours;
/// samples without 4 usable neighbours on each side within 12 samples are
/// skipped; returns samples = 0 and zero stds when no sample qualifies.
/// The samples are predicted on `threads` threads (0: every core), with the
/// same result for any number.
PoseNoise estimate_pose_noise(std::span<const std::vector<PoseMatrix>> inputs,
                              unsigned threads = 1);

}  // namespace contactid
