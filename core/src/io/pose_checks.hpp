// The validity rules every parsed pose sample obeys, whatever its format.
#pragma once

#include <string>

#include "contactid/pose.hpp"

namespace contactid::io::detail {

/// Checks `sample` (its line already set) and brings its quaternion to unit
/// norm: within kQuaternionNormTolerance it is normalised, beyond it throws.
/// `previous` is the sample before it in the stream, or nullptr for the first;
/// t must be strictly greater than previous->t.
/// \throw InputError(source, sample.line, reason)
void validate_sample(PoseSample& sample, const PoseSample* previous, const std::string& source);

/// \throw InputError(trajectory.source, 0, reason) when it holds no samples;
///        `what` says what was found instead ("empty file", "only a header").
void require_samples(const Trajectory& trajectory, const std::string& what);

}  // namespace contactid::io::detail
