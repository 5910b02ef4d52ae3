#include "noise_moments.hpp"

namespace contactid::refinement {

bool noise_moments(const NoisyFunction& r, const std::array<bool, 6>& moves, double step,
                   NoiseMoments& out) {
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  Eigen::VectorXd base, plus, minus;
  if (!r(Vector6::Zero(), base)) return false;
  const Eigen::Index m = base.size();
  const auto at = [&](const Vector6& u, Eigen::VectorXd& value) {
    return r(u, value) && value.size() == m;
  };
  out.first_order = Eigen::MatrixXd::Zero(m, m);
  out.second_order = Eigen::MatrixXd::Zero(m, m);
  out.shift = Eigen::VectorXd::Zero(m);
  const double h2 = step * step;
  std::array<Eigen::VectorXd, 6> diagonal;  // d2r / du_k^2
  for (int k = 0; k < 6; ++k) {
    if (!moves[k]) continue;
    const Vector6 u = step * Vector6::Unit(k);
    if (!at(u, plus) || !at(-u, minus)) return false;
    const Eigen::VectorXd g = (plus - minus) / (2.0 * step);
    diagonal[k] = (plus - 2.0 * base + minus) / h2;
    out.first_order += g * g.transpose();
    out.second_order += 0.5 * diagonal[k] * diagonal[k].transpose();
    out.shift += 0.5 * diagonal[k];
  }
  // Along u_k + u_l the second difference is H_kk + 2 H_kl + H_ll.
  for (int k = 0; k < 6; ++k)
    for (int l = k + 1; l < 6; ++l) {
      if (!moves[k] || !moves[l]) continue;
      const Vector6 u = step * (Vector6::Unit(k) + Vector6::Unit(l));
      if (!at(u, plus) || !at(-u, minus)) return false;
      const Eigen::VectorXd mixed =
          0.5 * ((plus - 2.0 * base + minus) / h2 - diagonal[k] - diagonal[l]);
      out.second_order += mixed * mixed.transpose();  // H_kl and H_lk
    }
  return true;
}

}  // namespace contactid::refinement
