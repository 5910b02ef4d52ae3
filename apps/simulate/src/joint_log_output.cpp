#include "contactid/sim/joint_log_output.hpp"

#include <random>

#include "contactid/errors.hpp"
#include "contactid/robot/joint_trajectory.hpp"
#include "contactid/robot/kinematic_chain.hpp"

namespace contactid::sim {
namespace {

/// Starts for the first sample's IK when none is given: the middle of the
/// limits, then a few fixed configurations spread over them.
std::vector<Eigen::VectorXd> default_seeds(const robot::KinematicChain& chain) {
  const auto n = static_cast<Eigen::Index>(chain.dof());
  Eigen::VectorXd middle(n), half_range(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto& joint = chain.joints()[static_cast<std::size_t>(j)];
    middle(j) = joint.has_limits ? 0.5 * (joint.lower + joint.upper) : 0.0;
    half_range(j) = joint.has_limits ? 0.5 * (joint.upper - joint.lower) : 3.14159;
  }
  std::vector<Eigen::VectorXd> seeds{middle};
  std::mt19937_64 rng(20260101);  // fixed: the same starts on every run
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int k = 0; k < 32; ++k) {
    Eigen::VectorXd s(n);
    for (Eigen::Index j = 0; j < n; ++j) s(j) = middle(j) + u(rng) * half_range(j);
    seeds.push_back(s);
  }
  return seeds;
}

Eigen::Isometry3d pose_of(const PoseSample& s) {
  const PoseMatrix m = to_matrix(s);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = m.R();
  T.translation() = m.p();
  return T;
}

}  // namespace

robot::JointLog simulate_joint_log(const SimResult& result, const JointLogRequest& request) {
  robot::KinematicChain chain =
      robot::load_kinematic_chain(request.urdf, request.base, request.tool);
  chain.set_tool_offset(request.tool_offset);
  Trajectory exact = result.exact;
  exact.source = "simulated poses";
  exact.labels = result.trajectory.labels;
  if (exact.samples.empty()) throw InputError(exact.source, 0, "no samples to convert");

  std::vector<Eigen::VectorXd> seeds;
  if (request.ik_seed) {
    if (static_cast<std::size_t>(request.ik_seed->size()) != chain.dof())
      throw ConfigError(request.urdf, 0,
                        "the IK seed has " + std::to_string(request.ik_seed->size()) +
                            " values; the chain has " + std::to_string(chain.dof()) + " joints");
    seeds.push_back(*request.ik_seed);
  } else {
    seeds = default_seeds(chain);
  }
  const Eigen::Isometry3d first = pose_of(exact.samples.front());
  std::optional<Eigen::VectorXd> start;
  for (const auto& s : seeds)
    if ((start = chain.inverse(first, s))) break;
  if (!start)
    throw InputError(exact.source, 0,
                     "the first pose is out of reach of '" + request.urdf +
                         "' from every IK start tried; place the task in the arm's workspace "
                         "or give --ik-seed");
  robot::JointLog log = robot::to_joint_log(chain, exact, *start);
  log.source = "simulated joint log";

  if (request.joint_noise > 0.0) {
    std::seed_seq seq{static_cast<std::uint32_t>(result.config.seed),
                      static_cast<std::uint32_t>(result.config.seed >> 32), 0x6a6f696eU};
    std::mt19937_64 rng(seq);
    std::normal_distribution<double> noise(0.0, request.joint_noise);
    for (Eigen::Index i = 0; i < log.q.rows(); ++i)
      for (Eigen::Index j = 0; j < log.q.cols(); ++j) log.q(i, j) += noise(rng);
  }
  return log;
}

}  // namespace contactid::sim
