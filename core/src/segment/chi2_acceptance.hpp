// The chi^2 acceptance of the windows' diagnostics, shared by the row scores
// (state_scores.cpp) and the exact-condition scores (exact_scores.cpp).
#pragma once

#include <cmath>

namespace contactid {

/// Standard normal quantile of the acceptance (99.9%).
inline constexpr double kAcceptanceZ = 3.090232;

/// Wilson-Hilferty approximation of the chi^2 quantile with `dof` degrees.
inline double chi2_quantile(double dof, double z) {
  const double c = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - c + z * std::sqrt(c), 3);
}

}  // namespace contactid
