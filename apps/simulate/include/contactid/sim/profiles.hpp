// Smooth scalar profiles on [0, 1] used to shape the simulated motions.
#pragma once

#include <algorithm>

namespace contactid::sim {

/// Minimum-jerk blend 10 x^3 - 15 x^4 + 6 x^5: 0 -> 1 with zero velocity and
/// acceleration at both ends. x is clamped to [0, 1].
inline double min_jerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

/// Bump 64 x^3 (1 - x)^3: 0 at both ends with zero velocity and acceleration,
/// 1 at x = 1/2. x is clamped to [0, 1].
inline double bump(double x) {
  x = std::clamp(x, 0.0, 1.0);
  const double y = x * (1.0 - x);
  return 64.0 * y * y * y;
}

}  // namespace contactid::sim
