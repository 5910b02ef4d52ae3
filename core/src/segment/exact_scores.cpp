#include "contactid/segment/exact_scores.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "../refine/exact_sample.hpp"
#include "../refine/noise_moments.hpp"
#include "chi2_acceptance.hpp"
#include "contactid/segment/state_rows.hpp"

namespace contactid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Relative step of the central differences in the parameters.
constexpr double kParameterStep = 1e-7;

}  // namespace

ExactConditionScorer::ExactConditionScorer(const StateModel& state, const FixedValues& fixed,
                                           const PoseNoise& noise, const ScoreSettings& settings)
    : state_(state) {
  const std::vector<std::string> names = state.exact_parameters();
  for (const BoundContact& c : state.contacts) {
    const PluginDescriptor& d = c.descriptor();
    std::vector<std::size_t> slots;
    for (std::uint32_t j = 0; j < d.exact_parameter_count; ++j)
      slots.push_back(static_cast<std::size_t>(
          std::find(names.begin(), names.end(), d.exact_parameters[j]) - names.begin()));
    slots_.push_back(std::move(slots));
    residuals_ += static_cast<Eigen::Index>(d.exact_residual_count);
  }
  log_kappa_ = std::log(settings.outlier_scale);
  shrink_ = 1.0 - 1.0 / (settings.outlier_scale * settings.outlier_scale);
  cap_ = settings.residual_cap;
  worst_ = static_cast<double>(residuals_) * (log_kappa_ - 0.5 * shrink_ * cap_);

  const auto p = static_cast<Eigen::Index>(names.size());
  values_.resize(p);
  values_covariance_ = Eigen::MatrixXd::Zero(p, p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const auto it = fixed.values.find(names[static_cast<std::size_t>(j)]);
    if (it == fixed.values.end() || !std::isfinite(it->second)) return;  // not known yet
    values_(j) = it->second;
    const auto row = fixed.covariance.find(names[static_cast<std::size_t>(j)]);
    if (row == fixed.covariance.end()) continue;
    for (Eigen::Index k = 0; k < p; ++k) {
      const auto c = row->second.find(names[static_cast<std::size_t>(k)]);
      if (c != row->second.end()) values_covariance_(j, k) = c->second;
    }
  }
  values_covariance_ = 0.5 * (values_covariance_ + values_covariance_.transpose());
  factor_.setZero();
  factor_.diagonal().head<3>().setConstant(noise.position_std);
  factor_.diagonal().tail<3>().setConstant(noise.orientation_std);
  known_ = true;
}

bool ExactConditionScorer::whitened(const PoseMatrix& pose, Eigen::VectorXd& e) const {
  if (!known_ || pose.excluded) return false;
  const auto at = [&](const PoseMatrix& where, const Eigen::VectorXd& v, Eigen::VectorXd& out) {
    out.resize(residuals_);
    return refinement::exact_residuals(state_, slots_, where, v.data(), out.data());
  };
  Eigen::VectorXd r, plus, minus;
  if (!at(pose, values_, r)) return false;
  const refinement::NoisyFunction along = [&](const Eigen::Matrix<double, 6, 1>& u,
                                              Eigen::VectorXd& value) {
    return at(moved_along(pose, factor_ * u), values_, value);
  };
  std::array<bool, 6> moves{};
  for (int k = 0; k < 6; ++k) moves[static_cast<std::size_t>(k)] = factor_(k, k) > 0.0;
  refinement::NoiseMoments moments;
  if (!refinement::noise_moments(along, moves, refinement::kNoiseMomentStep, moments)) return false;
  Eigen::MatrixXd J(residuals_, values_.size());
  Eigen::VectorXd moved = values_;
  for (Eigen::Index j = 0; j < values_.size(); ++j) {
    const double h = kParameterStep * (1.0 + std::abs(values_(j)));
    moved(j) = values_(j) + h;
    const bool up = at(pose, moved, plus);
    moved(j) = values_(j) - h;
    const bool down = at(pose, moved, minus);
    moved(j) = values_(j);
    if (!up || !down) return false;
    J.col(j) = (plus - minus) / (2.0 * h);
  }
  const Eigen::MatrixXd C =
      moments.first_order + moments.second_order + J * values_covariance_ * J.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success || !(C.diagonal().minCoeff() > 0.0)) return false;
  e = llt.matrixL().solve(r - moments.shift);
  return true;
}

double ExactConditionScorer::score(const PoseMatrix& pose, double* residual_std,
                                   unsigned char* accepted) const {
  Eigen::VectorXd e;
  if (!whitened(pose, e)) return worst_;
  double score = 0.0;
  for (Eigen::Index k = 0; k < residuals_; ++k)
    score += log_kappa_ - 0.5 * shrink_ * std::min(e(k) * e(k), cap_);
  if (residual_std) *residual_std = std::sqrt(e.squaredNorm() / static_cast<double>(residuals_));
  if (accepted)
    *accepted = e.squaredNorm() <= chi2_quantile(static_cast<double>(residuals_), kAcceptanceZ);
  return score;
}

FixedValues exact_parameter_values(const StateModel& state, const EstimationResult& estimate) {
  FixedValues fixed;
  for (const auto& name : state.exact_parameters()) {
    const auto it = estimate.parameters.find(name);
    if (it == estimate.parameters.end() || !std::isfinite(it->second.value)) continue;
    fixed.values[name] = it->second.value;
    fixed.covariance[name][name] = it->second.std * it->second.std;
  }
  return fixed;
}

StateScores exact_condition_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                                   const FixedValues& fixed, const PoseNoise& noise,
                                   const ScoreSettings& settings) {
  const std::size_t n = poses.size();
  StateScores out;
  out.score.resize(n);
  out.windows.r2.assign(n, kNaN);
  out.windows.condition.assign(n, kNaN);
  out.windows.residual_std.assign(n, kNaN);
  out.windows.accepted.assign(n, 0);
  const ExactConditionScorer scorer(state, fixed, noise, settings);
  for (std::size_t i = 0; i < n; ++i)
    out.score[i] = scorer.score(poses[i], &out.windows.residual_std[i], &out.windows.accepted[i]);
  return out;
}

}  // namespace contactid
