// Joint limits of the URDF against a joint log.
//
// Exceeding a limit is a warning, not an error. Forward kinematics is defined
// beyond the limits, so the poses stay right; the usual causes are harmless
// (encoder noise on a joint parked at its limit, URDF limits set as
// conservative software limits, a joint declared revolute that the controller
// lets wrap); the harmful ones (a log in degrees, a column of another joint)
// show as large excesses, which the warning states with the worst value so
// that they cannot be missed. One warning per joint, at the line of its first
// offending sample.
#pragma once

#include <string>
#include <vector>

#include "contactid/robot/joint_log.hpp"
#include "contactid/robot/kinematic_chain.hpp"

namespace contactid::robot {

/// "file:line: joint 'j' = v is above its upper limit u (URDF line k); n of m
/// samples are outside [lower, upper], the worst by d (at line l)".
std::vector<std::string> joint_limit_warnings(const KinematicChain& chain, const JointLog& log);

}  // namespace contactid::robot
