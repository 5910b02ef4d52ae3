#include "exact_sample.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "contactid/segment/state_rows.hpp"
#include "noise_moments.hpp"
#include "whitened_residual.hpp"

namespace contactid::refinement {
namespace {

// The pose the rigid conditions see: the sample's, turned by the angles,
// the free ones from the blocks.
PoseMatrix turned(const ExactSample& s, const TiltModel& tilt, const PoseMatrix& pose,
                  const double* v) {
  if (!tilt.any_free() && tilt.angles == std::array<double, kTiltAngles>{}) return pose;
  std::array<double, kTiltAngles> angles = tilt.angles;
  for (std::size_t k = 0; k < kTiltAngles; ++k)
    if (s.tilt_slot[k] >= 0) angles[k] = v[s.tilt_slot[k]];
  return tilted_pose(pose, angles, tilt.pivot);
}

bool raw_residuals(const ExactSample& s, const PoseMatrix& pose, const double* v, double* out) {
  return exact_residuals(*s.state, s.slots, pose, v, out);
}

}  // namespace

bool exact_residuals(const StateModel& state, const std::vector<std::vector<std::size_t>>& slots,
                     const PoseMatrix& pose, const double* v, double* out) {
  const PoseView view = pose.view();
  double parameters[kMaxExactParameters];  // the registry refuses more
  Eigen::Index at = 0;
  for (std::size_t c = 0; c < state.contacts.size(); ++c) {
    const BoundContact& contact = state.contacts[c];
    for (std::size_t j = 0; j < slots[c].size(); ++j) parameters[j] = v[slots[c][j]];
    const auto count = static_cast<std::size_t>(contact.descriptor().exact_residual_count);
    if (!contact.model->exact_residual(view, std::span<const double>(parameters, slots[c].size()),
                                       std::span<double>(out + at, count)))
      return false;
    for (std::size_t i = 0; i < count; ++i)
      if (!std::isfinite(out[at + static_cast<Eigen::Index>(i)])) return false;
    at += static_cast<Eigen::Index>(count);
  }
  return true;
}

bool exact_defined(const ExactSample& s, const TiltModel& tilt, const double* v) {
  std::vector<double> r(static_cast<std::size_t>(s.residuals));
  Eigen::MatrixXd jacobian;
  return whitened_exact_jacobian(s, tilt, v, r.data(), jacobian);
}

bool whitened_exact(const ExactSample& s, const TiltModel& tilt, const double* v, double* out,
                    bool at_weight_pose) {
  if (s.retired) return false;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSampleRows, 1> r(s.residuals);
  const PoseMatrix& pose = at_weight_pose ? s.weight_pose : s.pose;
  if (!raw_residuals(s, turned(s, tilt, pose, v), v, r.data())) return false;
  Eigen::Map<Eigen::VectorXd>(out, s.residuals) = s.whitening * (r - s.shift);
  return true;
}

bool whitened_exact_jacobian(const ExactSample& s, const TiltModel& tilt, const double* v,
                             double* out, Eigen::MatrixXd& jacobian, bool at_weight_pose) {
  if (!whitened_exact(s, tilt, v, out, at_weight_pose)) return false;
  const auto n = static_cast<Eigen::Index>(s.blocks.size());
  jacobian.resize(s.residuals, n);
  std::vector<double> moved(v, v + n);
  Eigen::VectorXd plus(s.residuals), minus(s.residuals);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double h = 1e-7 * (1.0 + std::abs(v[j]));
    moved[static_cast<std::size_t>(j)] = v[j] + h;
    const bool up = whitened_exact(s, tilt, moved.data(), plus.data(), at_weight_pose);
    moved[static_cast<std::size_t>(j)] = v[j] - h;
    const bool down = whitened_exact(s, tilt, moved.data(), minus.data(), at_weight_pose);
    moved[static_cast<std::size_t>(j)] = v[j];
    // One-sided beside the edge of the condition's domain (the peg's c4
    // where the tip rim barely crosses the surface plane): Ceres' solve
    // fails outright on a Jacobian it cannot have at a point it has accepted.
    const Eigen::Map<const Eigen::VectorXd> at(out, s.residuals);
    if (up && down)
      jacobian.col(j) = (plus - minus) / (2.0 * h);
    else if (up)
      jacobian.col(j) = (plus - at) / h;
    else if (down)
      jacobian.col(j) = (at - minus) / h;
    else
      return false;
  }
  return true;
}

bool refresh_exact_weights(ExactSample& s, const TiltModel& tilt, const double* v) {
  const Eigen::Index m = s.residuals;
  // r at the weight pose moved by F u, u in noise stds.
  const NoisyFunction at = [&](const Eigen::Matrix<double, 6, 1>& u, Eigen::VectorXd& r) {
    r.resize(m);
    return raw_residuals(s, turned(s, tilt, moved_along(s.weight_pose, s.factor * u), v), v,
                         r.data());
  };
  std::array<bool, 6> moves{};
  for (int k = 0; k < 6; ++k) moves[k] = s.factor.col(k).norm() > 0.0;
  NoiseMoments moments;
  if (!noise_moments(at, moves, kNoiseMomentStep, moments)) return false;
  Eigen::MatrixXd C = moments.first_order + moments.second_order;
  C.diagonal() *= 1.0 + kCovarianceFloor;
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success) return false;
  s.whitening = llt.matrixL().solve(Eigen::MatrixXd::Identity(m, m));
  s.shift = moments.shift;
  return true;
}

std::vector<double> exact_block_values(const ExactSample& s, const std::vector<double>& values) {
  std::vector<double> out;
  out.reserve(s.blocks.size());
  for (std::size_t b : s.blocks) out.push_back(values[b]);
  return out;
}

}  // namespace contactid::refinement
