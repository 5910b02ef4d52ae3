#include "pose_checks.hpp"

#include <cmath>
#include <limits>

#include "contactid/errors.hpp"
#include "contactid/io/pose_io.hpp"
#include "text_scan.hpp"

namespace contactid::io::detail {

namespace {

// A quaternion this close to unit norm is unit up to rounding: dividing by its
// computed norm would only churn the last bits and break exact round trips.
constexpr double kAlreadyUnit = 8.0 * std::numeric_limits<double>::epsilon();

void normalise_quaternion(PoseSample& sample, const std::string& source) {
  auto& q = sample.q;
  const double squared = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (std::abs(squared - 1.0) <= kAlreadyUnit) return;
  const double norm = std::sqrt(squared);
  if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) {
    throw InputError(source, sample.line,
                     "quaternion (w, x, y, z) = (" + format_shortest(q[0]) + ", " +
                         format_shortest(q[1]) + ", " + format_shortest(q[2]) + ", " +
                         format_shortest(q[3]) + ") has norm " + format_shortest(norm) +
                         "; a unit quaternion is required (tolerance " +
                         format_shortest(kQuaternionNormTolerance) + ")");
  }
  for (double& c : q) c /= norm;
}

}  // namespace

void validate_sample(PoseSample& sample, const PoseSample* previous, const std::string& source) {
  normalise_quaternion(sample, source);
  if (previous != nullptr && !(sample.t > previous->t)) {
    throw InputError(source, sample.line,
                     "time t = " + format_shortest(sample.t) +
                         " is not after t = " + format_shortest(previous->t) + " on line " +
                         std::to_string(previous->line) + "; t must be strictly increasing");
  }
}

void require_samples(const Trajectory& trajectory, const std::string& what) {
  if (trajectory.samples.empty()) {
    throw InputError(trajectory.source, 0, "no pose samples (" + what + ")");
  }
}

}  // namespace contactid::io::detail
