// The Ceres cost of one ExactSample: its whitened exact residuals, one
// scalar parameter block per global it reads, with the Jacobian of
// whitened_exact_jacobian (central differences: the plugin ABI carries
// values only, and Ceres' own NumericDiff takes its step relative to the
// value, which is tiny for an angle near zero).
#pragma once

#include <ceres/cost_function.h>

#include <algorithm>

#include "exact_sample.hpp"

namespace contactid::refinement {

class ExactCost final : public ceres::CostFunction {
 public:
  ExactCost(const ExactSample& sample, const TiltModel& tilt) : sample_(sample), tilt_(tilt) {
    set_num_residuals(static_cast<int>(sample.residuals));
    for (std::size_t b = 0; b < sample.blocks.size(); ++b)
      mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (sample_.retired) {  // no longer part of the problem (refine_problem.hpp)
      std::fill(residuals, residuals + sample_.residuals, 0.0);
      for (std::size_t j = 0; jacobians && j < sample_.blocks.size(); ++j)
        if (jacobians[j]) std::fill(jacobians[j], jacobians[j] + sample_.residuals, 0.0);
      return true;
    }
    std::vector<double> v(sample_.blocks.size());
    for (std::size_t j = 0; j < v.size(); ++j) v[j] = parameters[j][0];
    if (!jacobians) return whitened_exact(sample_, tilt_, v.data(), residuals);
    Eigen::MatrixXd J;
    if (!whitened_exact_jacobian(sample_, tilt_, v.data(), residuals, J)) return false;
    for (std::size_t j = 0; j < v.size(); ++j)
      if (jacobians[j])
        for (Eigen::Index i = 0; i < J.rows(); ++i)
          jacobians[j][i] = J(i, static_cast<Eigen::Index>(j));
    return true;
  }

 private:
  const ExactSample& sample_;  // owned by the Problem, which outlives the solve
  const TiltModel& tilt_;
};

}  // namespace contactid::refinement
