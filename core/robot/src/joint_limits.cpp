#include "contactid/robot/joint_limits.hpp"

#include <cmath>
#include <sstream>

#include "contactid/errors.hpp"

namespace contactid::robot {

std::vector<std::string> joint_limit_warnings(const KinematicChain& chain, const JointLog& log) {
  std::vector<std::string> warnings;
  const auto& joints = chain.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const JointInfo& joint = joints[j];
    if (!joint.has_limits) continue;
    std::size_t outside = 0, first = 0, worst = 0;
    double worst_excess = 0.0;
    for (std::size_t i = 0; i < log.size(); ++i) {
      const double v = log.q(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      const double excess = std::max(v - joint.upper, joint.lower - v);
      if (!(excess > 0.0)) continue;
      if (outside++ == 0) first = i;
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = i;
      }
    }
    if (outside == 0) continue;
    const double v = log.q(static_cast<Eigen::Index>(first), static_cast<Eigen::Index>(j));
    std::ostringstream reason;
    reason << "joint '" << joint.name << "' = " << v << " is "
           << (v > joint.upper ? "above its upper" : "below its lower") << " limit "
           << (v > joint.upper ? joint.upper : joint.lower) << " (" << chain.source();
    if (joint.line != 0) reason << " line " << joint.line;
    reason << "); " << outside << " of " << log.size() << " samples are outside [" << joint.lower
           << ", " << joint.upper << "], the worst by " << worst_excess << " (at line "
           << log.lines[worst] << ")";
    warnings.push_back(located_message(log.source, log.lines[first], reason.str()));
  }
  return warnings;
}

}  // namespace contactid::robot
