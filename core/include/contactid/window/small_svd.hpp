// Singular values of the small square matrices the window fits meet (the
// column-scaled triangle of a window's rows, k <= kMaxUnknowns), for their
// condition number: one SVD per window and state, which was most of the
// moving-window engine's time with Eigen's two-sided JacobiSVD (issue 5).
//
// One-sided (Hestenes) Jacobi on the rows: plane rotations orthogonalise them
// pairwise until every pair is orthogonal to k * eps relative to their norms;
// the singular values are then the row norms. It needs no U or V, computes
// the values to high relative accuracy (Demmel & Veselic 1992: as accurate as
// the two-sided method, and more so on graded matrices), and its cost is
// latency (a square root and a division per pair), so the pairs are visited
// in a round-robin order that makes each round's pairs independent of one
// another and lets the processor overlap them. Nothing is allocated.
//
// Should a matrix not converge in kMaxSweeps sweeps (not seen: the tests'
// window-like triangles take 3-7 sweeps), the values come from Eigen's
// JacobiSVD instead.
#pragma once

#include <Eigen/Core>

#include "contactid/window/row_factor.hpp"

namespace contactid::window {

using SingularValueVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxUnknowns, 1>;

/// The singular values of `square` (k x k, k <= kMaxUnknowns), largest first;
/// all NaN when an entry is not finite. `sweeps`, if given, receives the
/// Jacobi sweeps taken (the last one finds every pair orthogonal), 0 when
/// there was nothing to do (zero, empty or not finite), -1 when the values
/// came from Eigen's JacobiSVD.
/// \throw std::invalid_argument when it is not square or k > kMaxUnknowns.
SingularValueVector small_singular_values(const Eigen::Ref<const Eigen::MatrixXd>& square,
                                          int* sweeps = nullptr);

/// s_max / s_min of a square matrix of any size (above kMaxUnknowns by
/// Eigen's JacobiSVD): infinite when s_min is 0, 1 for an empty matrix, NaN
/// when an entry is not finite. \throw std::invalid_argument when not square.
double condition_number(const Eigen::Ref<const Eigen::MatrixXd>& square);

}  // namespace contactid::window
