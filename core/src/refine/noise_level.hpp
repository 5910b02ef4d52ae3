// Whether a refinement's chi2 is what the noise alone gives.
#pragma once

#include <cmath>

namespace contactid::refinement {

/// chi2 within five of its own std, sqrt(2 dof), of the dof. The misfit
/// limit (RefinementOptions::misfit_limit) is looser, for noise models that
/// are only roughly right; a fit above this, though within that limit, can be
/// a wrong answer the noise does not explain (the tilt search: both-tilt seed
/// 119, a hole tilt 2 deg off at chi2/dof 2.58 over 1542 dof, 44 of those std
/// above). False for a chi2/dof that is not finite or no dof.
inline bool at_noise_level(double chi2_per_dof, double dof) {
  if (!std::isfinite(chi2_per_dof) || !(dof > 0.0)) return false;
  return chi2_per_dof <= 1.0 + 5.0 * std::sqrt(2.0 / dof);
}

}  // namespace contactid::refinement
