#include "contactid/segment/fixed_prior.hpp"

#include <Eigen/Cholesky>

namespace contactid {

FixedSplit split_fixed(const std::vector<std::string>& unknowns, const FixedValues& fixed,
                       std::size_t fixable) {
  FixedSplit out;
  std::vector<double> values;
  for (std::size_t j = 0; j < unknowns.size(); ++j) {
    const auto it = j < fixable ? fixed.values.find(unknowns[j]) : fixed.values.end();
    if (it != fixed.values.end()) {
      out.fixed.push_back(static_cast<Eigen::Index>(j));
      values.push_back(it->second);
    } else {
      out.free.push_back(static_cast<Eigen::Index>(j));
    }
  }
  out.fixed_values =
      Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  const auto nf = static_cast<Eigen::Index>(out.fixed.size());
  const auto nfree = static_cast<Eigen::Index>(out.free.size());
  if (nf == 0) return out;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(nf, nf);
  for (Eigen::Index a = 0; a < nf; ++a)
    for (Eigen::Index c = 0; c < nf; ++c) {
      const auto row = fixed.covariance.find(unknowns[static_cast<std::size_t>(out.fixed[a])]);
      if (row == fixed.covariance.end()) continue;
      const auto it = row->second.find(unknowns[static_cast<std::size_t>(out.fixed[c])]);
      if (it != row->second.end()) C(a, c) = it->second;
    }
  Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() == Eigen::Success && C.diagonal().minCoeff() > 0.0) {
    out.prior = Eigen::MatrixXd::Zero(nf, nfree + nf);
    out.prior.rightCols(nf) = llt.matrixL().solve(Eigen::MatrixXd::Identity(nf, nf));
  }
  return out;
}

}  // namespace contactid
