#include "contactid/robot/joint_trajectory.hpp"

#include <sstream>

#include "contactid/errors.hpp"

namespace contactid::robot {

Trajectory to_trajectory(const KinematicChain& chain, const JointLog& log) {
  Trajectory out;
  out.source = log.source;
  out.labels = log.labels;
  out.samples.reserve(log.size());
  for (std::size_t i = 0; i < log.size(); ++i) {
    const Eigen::Isometry3d pose = chain.forward(log.sample(i));
    PoseSample s = make_sample(log.t[i], pose.linear(), pose.translation());
    s.line = log.lines[i];
    out.samples.push_back(s);
  }
  return out;
}

JointLog to_joint_log(const KinematicChain& chain, const Trajectory& poses,
                      const Eigen::VectorXd& seed, double max_step) {
  JointLog log;
  log.source = poses.source;
  log.joint_names = chain.joint_names();
  log.labels = poses.labels;
  log.q.resize(static_cast<Eigen::Index>(poses.size()), static_cast<Eigen::Index>(chain.dof()));
  Eigen::VectorXd previous = seed;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const PoseMatrix m = to_matrix(poses.samples[i]);
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = m.R();
    target.translation() = m.p();
    const auto q = chain.inverse(target, previous);
    std::ostringstream where;
    where << "sample at t = " << poses.samples[i].t << " s";
    if (!q)
      throw InputError(poses.source, poses.samples[i].line,
                       where.str() + ": no joint values of '" + chain.source() +
                           "' reach this pose (out of reach, or a singularity on the way); "
                           "move the task into the arm's workspace or start from another seed");
    if (i > 0 && (*q - previous).cwiseAbs().maxCoeff() > max_step)
      throw InputError(poses.source, poses.samples[i].line,
                       where.str() +
                           ": the inverse kinematics jumped to another branch of the arm "
                           "(a singularity is near); start from another seed");
    log.q.row(static_cast<Eigen::Index>(i)) = q->transpose();
    log.t.push_back(poses.samples[i].t);
    log.lines.push_back(poses.samples[i].line);
    previous = *q;
  }
  return log;
}

}  // namespace contactid::robot
