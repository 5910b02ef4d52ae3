// window::fit_window's estimate, chi^2 and rank without its singular value
// decomposition when a cheap bound already decides the rank.
//
// fit_window computes the column-scaled condition number by a Jacobi SVD on
// every call, only to choose between back substitution (condition below
// 1 / rank_threshold: full rank) and the column-pivoted QR; in the stream
// those SVDs were ~40% of the time per sample (16 fits per sample on the
// peg-in-hole network). The scaled triangle S has unit columns, so
// s_max >= 1 and ||S||_F = sqrt(k), and with f = ||S^-1||_F:
//     f / sqrt(k) <= condition <= sqrt(k) f.
// One triangular inverse (O(k^3 / 3)) thus settles the choice whenever the
// condition is not within a factor kMargin of the threshold; then the branch
// fit_window would take is run as it runs it, so x, chi2 and rank are the
// same to the bit. Near the threshold, or on a non-finite bound, fit_window
// itself is called. `condition` is not computed (NaN) unless fit_window was.
#pragma once

#include "contactid/window/row_factor.hpp"
#include "contactid/window/window_fit.hpp"

namespace contactid::stream {

window::WindowFit certified_fit(const window::RowFactor& factor,
                                double rank_threshold = window::kRankThreshold);

}  // namespace contactid::stream
