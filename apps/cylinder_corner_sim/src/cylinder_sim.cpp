// The timeline of the cylinder-on-a-box generator: contact phases from
// contact_poses.cpp, free moves between them, sampling, labels and noise.
#include "contactid/cylsim/cylinder_sim.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

namespace contactid::cylsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Phase {
  std::string state;
  double duration;
  std::function<Pose(double)> pose;  // s in [0, duration]
};

Pose lifted(Pose pose, double height) {
  pose.p.z() += height;
  return pose;
}

// From `from` to `to` with a bump of `lift` in between: slerp for the
// rotation, a straight line plus lift sin(pi s) for the position.
std::function<Pose(double)> free_move(const Pose& from, const Pose& to, double lift,
                                      double duration) {
  return [=](double s) {
    const double f = s / duration;
    const Eigen::Quaterniond q = Eigen::Quaterniond(from.R).slerp(f, Eigen::Quaterniond(to.R));
    const Eigen::Vector3d p =
        (1.0 - f) * from.p + f * to.p + lift * std::sin(kPi * f) * Eigen::Vector3d::UnitZ();
    return Pose{q.toRotationMatrix(), p};
  };
}

std::vector<Phase> timeline(const CylinderSimConfig& c) {
  const Pose corner_start = corner_pose(c, 0.0), corner_end = corner_pose(c, c.corner_duration);
  const Pose edge_start = edge_pose(c, 0.0), edge_end = edge_pose(c, c.edge_duration);
  const double T = c.free_duration;
  return {
      {"free", T, free_move(lifted(corner_start, c.lift), corner_start, 0.0, T)},
      {"corner", c.corner_duration, [&c](double s) { return corner_pose(c, s); }},
      {"free", T, free_move(corner_end, edge_start, c.lift, T)},
      {"edge", c.edge_duration, [&c](double s) { return edge_pose(c, s); }},
      {"free", T, free_move(edge_end, lifted(edge_end, c.lift), 0.0, T)},
  };
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

void CylinderSimConfig::validate() const {
  require(cylinder_radius > 0.0 && cylinder_radius < 1.0, "cylinder radius must be in (0, 1) m");
  require(corner.allFinite(), "the corner must be finite");
  require(rate > 0.0 && rate <= 10000.0, "rate must be in (0, 10000] Hz");
  require(position_noise >= 0.0 && std::isfinite(position_noise), "position noise must be >= 0");
  require(orientation_noise >= 0.0 && orientation_noise < 0.1,
          "orientation noise must be in [0, 0.1) rad");
  for (double d : {free_duration, corner_duration, edge_duration})
    require(d > 0.0 && d <= 600.0, "phase durations must be in (0, 600] s");
  require(edge_tilt - edge_rock_amplitude > 1.0 * kDeg,
          "edge tilt minus rocking amplitude must stay above 1 deg (the cylinder would lie on "
          "the box's top face)");
  require(edge_swing_amplitude < 60.0 * kDeg, "edge swing amplitude must be below 60 deg");
  require(pivot_amplitude < 30.0 * kDeg, "pivot amplitude must be below 30 deg");
}

CylinderSimResult simulate_cylinder(const CylinderSimConfig& config) {
  config.validate();
  CylinderSimResult result;
  result.config = config;
  result.noisy.source = result.exact.source = "contactid-cylinder-sim";
  std::mt19937_64 rng(config.seed);
  std::normal_distribution<double> normal(0.0, 1.0);

  const std::vector<Phase> phases = timeline(config);
  std::vector<double> begins;  // phase k owns [begins[k], begins[k + 1]); the last its end too
  double total = 0.0;
  for (const Phase& phase : phases) {
    begins.push_back(total);
    total += phase.duration;
  }
  const auto count = static_cast<std::size_t>(std::floor(total * config.rate + 1e-9)) + 1;
  std::size_t k = 0, segment_phase = phases.size();
  for (std::size_t i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) / config.rate;
    while (k + 1 < phases.size() && t >= begins[k + 1] - 1e-9) ++k;
    if (k != segment_phase) {
      result.segments.push_back(
          TruthSegment{phases[k].state, begins[k], begins[k] + phases[k].duration, i, i});
      segment_phase = k;
    }
    result.segments.back().last = i;
    const Pose pose = phases[k].pose(t - begins[k]);
    result.exact.samples.push_back(make_sample(t, pose.R, pose.p));
    Eigen::Vector3d dp, omega;
    for (int a = 0; a < 3; ++a) dp[a] = config.position_noise * normal(rng);
    for (int a = 0; a < 3; ++a) omega[a] = config.orientation_noise * normal(rng);
    Eigen::Matrix3d R = pose.R;
    const double angle = omega.norm();
    if (angle > 0.0) R = R * Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
    result.noisy.samples.push_back(make_sample(t, R, pose.p + dp));
    result.noisy.labels.push_back(phases[k].state);
  }
  result.exact.labels = result.noisy.labels;
  return result;
}

}  // namespace contactid::cylsim
