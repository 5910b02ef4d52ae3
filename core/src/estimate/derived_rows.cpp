#include "derived_rows.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "contactid/errors.hpp"

namespace contactid {

std::vector<DerivedRow> derived_rows(const StateModel& state, const StateLayout& layout,
                                     const Solution& sol, std::size_t segment_slot,
                                     std::size_t contact_index) {
  const BoundContact& contact = state.contacts[contact_index];
  const auto& d = contact.descriptor();
  if (d.derived_count == 0) return {};
  const std::size_t P = contact.parameters.size(), K = d.coordinate_count;
  std::vector<double> params(P), coords(K, std::numeric_limits<double>::quiet_NaN());
  std::vector<Eigen::Index> param_col(P), coord_col(K, -1);
  for (std::size_t j = 0; j < P; ++j) {
    param_col[j] = std::find(layout.globals.begin(), layout.globals.end(), contact.parameters[j]) -
                   layout.globals.begin();
    params[j] = sol.x(param_col[j]);
  }
  std::size_t local = 0;
  for (std::size_t c = 0; c < contact_index; ++c)
    local += state.contacts[c].constant_coordinates.size();
  for (std::size_t i = 0; i < contact.constant_coordinates.size(); ++i) {
    const auto k = static_cast<std::size_t>(contact.constant_coordinates[i]);
    coord_col[k] = static_cast<Eigen::Index>(layout.local_column(segment_slot, local + i));
    coords[k] = sol.x(coord_col[k]);
  }
  std::vector<double> values(d.derived_count), jac(d.derived_count * (P + K));
  contact.model->derive(params, coords, values, jac);
  std::vector<DerivedRow> out;
  for (std::uint32_t q = 0; q < d.derived_count; ++q) {
    DerivedRow row{d.derived[q], values[q], Eigen::RowVectorXd::Zero(sol.x.size())};
    for (std::size_t j = 0; j < P; ++j) row.gradient(param_col[j]) += jac[q * (P + K) + j];
    for (std::size_t k = 0; k < K; ++k)
      if (coord_col[k] >= 0) row.gradient(coord_col[k]) += jac[q * (P + K) + P + k];
    if (!std::isfinite(row.value) || !row.gradient.allFinite())
      throw PluginError("contact model '" + std::string(d.name) + "' derived a non-finite '" +
                        row.name + "'");
    out.push_back(std::move(row));
  }
  return out;
}

ParameterEstimate combine(const std::vector<DerivedRow>& rows, const Eigen::MatrixXd& cov,
                          const std::string& source) {
  const auto k = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd J(k, cov.rows());
  Eigen::VectorXd v(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    J.row(i) = rows[static_cast<std::size_t>(i)].gradient;
    v(i) = rows[static_cast<std::size_t>(i)].value;
  }
  const Eigen::MatrixXd C = J * cov * J.transpose();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(C);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(k);
  const Eigen::VectorXd w = ldlt.solve(ones);
  const double denom = ones.dot(w);
  if (!(denom > 0) || !w.allFinite()) return {v.mean(), std::sqrt(C.mean()), source};
  return {w.dot(v) / denom, std::sqrt(1.0 / denom), source};
}

}  // namespace contactid
