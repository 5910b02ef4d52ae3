#include "contactid/segment/exact_scores.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "../refine/noise_moments.hpp"
#include "chi2_acceptance.hpp"
#include "contactid/closure/bound_contact.hpp"
#include "contactid/segment/state_rows.hpp"

namespace contactid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Relative step of the central differences in the parameters.
constexpr double kParameterStep = 1e-7;

struct ContactSlots {
  const BoundContact* contact;
  std::vector<std::size_t> slots;  ///< into exact_parameter_names
  std::size_t residuals;
};

std::vector<ContactSlots> slots_of(const StateModel& state, const std::vector<std::string>& names) {
  std::vector<ContactSlots> out;
  for (const BoundContact& c : state.contacts) {
    const PluginDescriptor& d = c.descriptor();
    ContactSlots s{&c, {}, d.exact_residual_count};
    for (std::uint32_t j = 0; j < d.exact_parameter_count; ++j)
      s.slots.push_back(static_cast<std::size_t>(
          std::find(names.begin(), names.end(), d.exact_parameters[j]) - names.begin()));
    out.push_back(std::move(s));
  }
  return out;
}

// Every contact's residuals at `pose` for the parameter values `v`; false
// where one is undefined or not finite.
bool residuals_at(const std::vector<ContactSlots>& contacts, const PoseMatrix& pose,
                  const Eigen::VectorXd& v, Eigen::VectorXd& out) {
  std::size_t total = 0;
  for (const auto& c : contacts) total += c.residuals;
  out.resize(static_cast<Eigen::Index>(total));
  double parameters[kMaxExactParameters];
  Eigen::Index at = 0;
  const PoseView view = pose.view();
  for (const auto& c : contacts) {
    for (std::size_t j = 0; j < c.slots.size(); ++j)
      parameters[j] = v(static_cast<Eigen::Index>(c.slots[j]));
    if (!c.contact->model->exact_residual(view, std::span<const double>(parameters, c.slots.size()),
                                          std::span<double>(out.data() + at, c.residuals)))
      return false;
    at += static_cast<Eigen::Index>(c.residuals);
  }
  return out.allFinite();
}

}  // namespace

bool scored_by_exact_conditions(const StateModel& state,
                                std::span<const std::vector<PoseMatrix>> poses) {
  if (state.contacts.empty()) return false;
  for (const BoundContact& c : state.contacts)
    if (c.descriptor().exact_residual_count == 0) return false;
  ContactRows rows;
  for (const auto& input : poses)
    for (const PoseMatrix& pose : input)
      for (const BoundContact& c : state.contacts) {
        contact_rows(c, pose, rows);
        if (rows.count > 0) return false;
      }
  return true;
}

bool scored_by_exact_conditions(const StateModel& state) {
  return !state.contacts.empty() &&
         std::all_of(
             state.contacts.begin(), state.contacts.end(),
             [](const BoundContact& c) { return c.descriptor().exact_residual_count > 0; }) &&
         state.global_parameters().empty() && state.local_unknowns().empty();
}

std::vector<std::string> exact_parameter_names(const StateModel& state) {
  std::vector<std::string> out;
  for (const BoundContact& c : state.contacts) {
    const PluginDescriptor& d = c.descriptor();
    for (std::uint32_t j = 0; j < d.exact_parameter_count; ++j)
      if (std::find(out.begin(), out.end(), d.exact_parameters[j]) == out.end())
        out.emplace_back(d.exact_parameters[j]);
  }
  return out;
}

StateScores exact_condition_scores(const StateModel& state, std::span<const PoseMatrix> poses,
                                   const FixedValues& fixed, const PoseNoise& noise,
                                   const ScoreSettings& settings) {
  const std::size_t n = poses.size();
  StateScores out;
  out.windows.r2.assign(n, kNaN);
  out.windows.condition.assign(n, kNaN);
  out.windows.residual_std.assign(n, kNaN);
  out.windows.accepted.assign(n, 0);
  const std::vector<std::string> names = exact_parameter_names(state);
  const std::vector<ContactSlots> contacts = slots_of(state, names);
  Eigen::Index m = 0;
  for (const auto& c : contacts) m += static_cast<Eigen::Index>(c.residuals);
  const double log_kappa = std::log(settings.outlier_scale);
  const double shrink = 1.0 - 1.0 / (settings.outlier_scale * settings.outlier_scale);
  const double worst_sample =
      static_cast<double>(m) * (log_kappa - 0.5 * shrink * settings.residual_cap);
  out.score.assign(n, worst_sample);

  const auto p = static_cast<Eigen::Index>(names.size());
  Eigen::VectorXd v(p);
  Eigen::MatrixXd C_parameters = Eigen::MatrixXd::Zero(p, p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const auto it = fixed.values.find(names[static_cast<std::size_t>(j)]);
    if (it == fixed.values.end() || !std::isfinite(it->second)) return out;  // not known yet
    v(j) = it->second;
    const auto row = fixed.covariance.find(names[static_cast<std::size_t>(j)]);
    if (row == fixed.covariance.end()) continue;
    for (Eigen::Index k = 0; k < p; ++k) {
      const auto c = row->second.find(names[static_cast<std::size_t>(k)]);
      if (c != row->second.end()) C_parameters(j, k) = c->second;
    }
  }
  C_parameters = 0.5 * (C_parameters + C_parameters.transpose());

  Eigen::Matrix<double, 6, 6> factor = Eigen::Matrix<double, 6, 6>::Zero();
  factor.diagonal().head<3>().setConstant(noise.position_std);
  factor.diagonal().tail<3>().setConstant(noise.orientation_std);
  std::array<bool, 6> moves{};
  for (int k = 0; k < 6; ++k) moves[static_cast<std::size_t>(k)] = factor(k, k) > 0.0;

  Eigen::VectorXd r, plus, minus;
  Eigen::MatrixXd J(m, p);
  for (std::size_t i = 0; i < n; ++i) {
    const PoseMatrix& pose = poses[i];
    if (pose.excluded || !residuals_at(contacts, pose, v, r)) continue;
    const refinement::NoisyFunction along = [&](const Eigen::Matrix<double, 6, 1>& u,
                                                Eigen::VectorXd& value) {
      return residuals_at(contacts, moved_along(pose, factor * u), v, value);
    };
    refinement::NoiseMoments moments;
    if (!refinement::noise_moments(along, moves, refinement::kNoiseMomentStep, moments)) continue;
    bool ok = true;
    Eigen::VectorXd moved = v;
    for (Eigen::Index j = 0; j < p && ok; ++j) {
      const double h = kParameterStep * (1.0 + std::abs(v(j)));
      moved(j) = v(j) + h;
      ok = residuals_at(contacts, pose, moved, plus);
      moved(j) = v(j) - h;
      ok = ok && residuals_at(contacts, pose, moved, minus);
      moved(j) = v(j);
      if (ok) J.col(j) = (plus - minus) / (2.0 * h);
    }
    if (!ok) continue;
    const Eigen::MatrixXd C =
        moments.first_order + moments.second_order + J * C_parameters * J.transpose();
    const Eigen::LLT<Eigen::MatrixXd> llt(C);
    if (llt.info() != Eigen::Success || !(C.diagonal().minCoeff() > 0.0)) continue;
    const Eigen::VectorXd e = llt.matrixL().solve(r - moments.shift);
    double score = 0.0;
    for (Eigen::Index k = 0; k < m; ++k)
      score += log_kappa - 0.5 * shrink * std::min(e(k) * e(k), settings.residual_cap);
    out.score[i] = score;
    out.windows.residual_std[i] = std::sqrt(e.squaredNorm() / static_cast<double>(m));
    out.windows.accepted[i] =
        e.squaredNorm() <= chi2_quantile(static_cast<double>(m), kAcceptanceZ);
  }
  return out;
}

}  // namespace contactid
