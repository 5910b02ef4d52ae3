// A sample's pose predicted from its neighbours alone: where the weights of
// its rows are evaluated.
//
// The rows' covariance (and their second-order shift under the noise) depends
// on the pose through its derivatives, which near an upright peg vary as
// 1/sin(tilt). Evaluated at the noisy pose itself, the weights correlate with
// the sample's own noise, and that correlation biases every estimate at
// second order: -0.044 mm in the peg radius of the default insertion, twice
// its Cramér-Rao std. A prediction that leaves the sample out is independent
// of its noise.
#pragma once

#include <vector>

#include "contactid/pose.hpp"

namespace contactid::refinement {

/// The cubic in time, fitted by least squares through up to 4 usable
/// (not excluded) samples on each side of `centre` within 8 samples, of the
/// position and of the orientation's rotation vector relative to the nearest
/// of them, evaluated at the sample's time. The sample's own pose when fewer
/// than 5 neighbours qualify.
PoseMatrix neighbour_pose(const std::vector<PoseMatrix>& poses, std::size_t centre);

}  // namespace contactid::refinement
