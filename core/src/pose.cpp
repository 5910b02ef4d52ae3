#include "contactid/pose.hpp"

namespace contactid {

PoseMatrix to_matrix(const PoseSample& sample) {
  const Eigen::Quaterniond q(sample.q[0], sample.q[1], sample.q[2], sample.q[3]);
  PoseMatrix m;
  m.t = sample.t;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.rotation.data()) =
      q.normalized().toRotationMatrix();
  m.position = sample.p;
  return m;
}

std::vector<PoseMatrix> to_matrices(const Trajectory& trajectory) {
  std::vector<PoseMatrix> out;
  out.reserve(trajectory.size());
  for (const auto& s : trajectory.samples) out.push_back(to_matrix(s));
  return out;
}

PoseSample make_sample(double t, const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one canonical sign keeps logs diff-able
  PoseSample s;
  s.t = t;
  s.p = {p.x(), p.y(), p.z()};
  s.q = {q.w(), q.x(), q.y(), q.z()};
  return s;
}

}  // namespace contactid
