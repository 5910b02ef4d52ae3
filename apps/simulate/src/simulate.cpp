#include "contactid/sim/simulate.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace contactid::sim {
namespace {

// Index of the first sample at or after time t; the tolerance absorbs i / rate
// landing a rounding error below a boundary that is a whole number of samples.
std::size_t first_sample_at(double t, double rate) {
  return static_cast<std::size_t>(std::ceil(t * rate - 1e-9));
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

// Carries a pose of the peg frame G' in the upright environment E to the tool
// frame G in W: the environment is turned by R_e about the hole centre c on
// the surface, and the robot reports G with R_WG' = R_WG R_g.
class Misalignment {
 public:
  explicit Misalignment(const SimConfig& c)
      : hole_tilted_(c.hole_tilt_x != 0.0 || c.hole_tilt_y != 0.0),
        grasp_tilted_(c.grasp_tilt_x != 0.0 || c.grasp_tilt_y != 0.0),
        R_e_(rotation_from_vector({c.hole_tilt_x, c.hole_tilt_y, 0.0})),
        R_g_transposed_(rotation_from_vector({c.grasp_tilt_x, c.grasp_tilt_y, 0.0}).transpose()),
        pivot_(c.hole_center_x, c.hole_center_y, c.surface_height) {}

  bool any() const { return hole_tilted_ || grasp_tilted_; }

  Pose reported(Pose pose) const {
    // Each part is skipped when its tilt is zero, so that an untilted part
    // leaves the pose bit-identical rather than multiplied by an identity.
    if (grasp_tilted_) pose.R = pose.R * R_g_transposed_;
    if (hole_tilted_) pose = Pose{R_e_ * pose.R, pivot_ + R_e_ * (pose.p - pivot_)};
    return pose;
  }

 private:
  bool hole_tilted_;
  bool grasp_tilted_;
  Eigen::Matrix3d R_e_;
  Eigen::Matrix3d R_g_transposed_;
  Eigen::Vector3d pivot_;
};

}  // namespace

SimResult simulate(const SimConfig& config) {
  const Timeline timeline(config);  // validates
  SimResult result;
  result.config = config;
  const auto& phases = timeline.phases();
  const double rate = config.rate;
  const std::size_t count =
      static_cast<std::size_t>(std::floor(timeline.duration() * rate + 1e-9)) + 1;

  Truth& truth = result.truth;
  truth.parameters = {
      {"peg_radius", config.peg_radius},         {"peg_length", config.peg_length},
      {"surface_height", config.surface_height}, {"hole_center_x", config.hole_center_x},
      {"hole_center_y", config.hole_center_y},   {"hole_radius", config.hole_radius}};
  const Misalignment misalignment(config);
  // Only listed when present, so untilted truth files keep their six entries.
  if (misalignment.any()) {
    truth.parameters.insert(truth.parameters.end(), {{"environment_tilt_x", config.hole_tilt_x},
                                                     {"environment_tilt_y", config.hole_tilt_y},
                                                     {"grasp_tilt_x", config.grasp_tilt_x},
                                                     {"grasp_tilt_y", config.grasp_tilt_y}});
  }
  truth.insertions = timeline.insertions();
  truth.c23_start_tilt = effective_c23_start_tilt(config);
  truth.c2_heading_amplitude = effective_c2_heading_amplitude(config);

  std::mt19937_64 rng(config.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Trajectory& noisy = result.trajectory;
  Trajectory& exact = result.exact;
  noisy.source = "simulated";
  exact.source = "simulated";
  noisy.samples.reserve(count);
  exact.samples.reserve(count);
  noisy.labels.reserve(count);

  for (std::size_t k = 0; k < phases.size(); ++k) {
    const Phase& ph = phases[k];
    const std::size_t first = first_sample_at(ph.t_begin, rate);
    const std::size_t end =
        k + 1 < phases.size() ? first_sample_at(phases[k + 1].t_begin, rate) : count;
    const std::string label(state_name(ph.state));
    truth.segments.push_back(
        Segment{label, ph.insertion, ph.t_begin, ph.t_begin + ph.duration, first, end - 1});
    for (const Bounce& b : ph.imperfections.bounces)
      truth.bounces.push_back(BounceTruth{label, ph.insertion, ph.t_begin + b.tau_begin,
                                          ph.t_begin + b.tau_begin + b.duration});
    for (std::size_t i = first; i < end; ++i) {
      const double t = static_cast<double>(i) / rate;
      const bool lifted_off = timeline.in_bounce(k, t - ph.t_begin);
      const Pose pose = misalignment.reported(timeline.pose(k, t - ph.t_begin));
      exact.samples.push_back(make_sample(t, pose.R, pose.p));
      Eigen::Vector3d dp, omega;
      for (int a = 0; a < 3; ++a) dp[a] = config.position_noise * normal(rng);
      for (int a = 0; a < 3; ++a) omega[a] = config.orientation_noise * normal(rng);
      Eigen::Matrix3d R = pose.R;
      const double angle = omega.norm();
      if (angle > 0.0) R = R * Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
      noisy.samples.push_back(make_sample(t, R, pose.p + dp));
      noisy.labels.push_back(lifted_off ? std::string(state_name(State::free)) : label);
    }
  }
  exact.labels = noisy.labels;
  return result;
}

}  // namespace contactid::sim
