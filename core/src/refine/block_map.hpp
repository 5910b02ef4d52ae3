// Which blocks one sample's rows touch, and dy/d(those blocks): the sparse
// pattern the Fisher information and the instrumented solve accumulate over
// (a sample reads its segment's constants and the globals, not the rest).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "refine_problem.hpp"

namespace contactid::refinement {

struct BlockMap {
  /// The blocks y reads, each once, then the sample's free tilt angles.
  std::vector<std::size_t> touched;
  /// dy/d(touched): one row per entry of y; the tilt angles' columns are 0
  /// (they enter the rows, not y).
  Eigen::MatrixXd dy;
};

BlockMap block_map(const SampleRows& s, const std::vector<double>& values);

/// Adds the touched x touched matrix `local` into the blocks x blocks `total`.
void scatter_add(const std::vector<std::size_t>& touched, const Eigen::MatrixXd& local,
                 Eigen::MatrixXd& total);

}  // namespace contactid::refinement
