#include "contactid/sim/timeline.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

namespace contactid::sim {

std::string_view state_name(State state) {
  switch (state) {
    case State::free:
      return "free";
    case State::c1:
      return "c1";
    case State::c2:
      return "c2";
    case State::c23:
      return "c23";
    case State::c4:
      return "c4";
  }
  return "free";
}

namespace {

// The first free phase starts, and the last ends, this far off a contact pose.
Pose retreat(const SimConfig& c, const Pose& contact) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  return Pose{contact.R * Eigen::AngleAxisd(c.retreat_tilt, axis).toRotationMatrix(),
              contact.p + c.retreat_height * Eigen::Vector3d::UnitZ()};
}

}  // namespace

Timeline::Timeline(const SimConfig& config) : config_(config) {
  validate(config_);
  const SimConfig& c = config_;
  double t = 0.0;
  double phi = 0.0;
  auto push = [&](State state, int insertion, double duration, bool spinning) {
    Phase ph;
    ph.state = state;
    ph.insertion = insertion;
    ph.t_begin = t;
    ph.duration = duration;
    ph.phi_begin = phi;
    ph.spinning = spinning;
    phases_.push_back(ph);
    t += duration;
    if (spinning) phi += c.spin_rate * duration;
  };
  auto push_free = [&](double duration) {
    if (duration > 0.0) push(State::free, -1, duration, false);
  };

  push_free(c.free_start_duration);
  for (int k = 0; k < c.insertions; ++k) {
    insertions_.push_back(insertion_geometry(c, k));
    if (k > 0) push_free(c.free_between_duration);
    if (c.c4_duration > 0.0) {
      push(State::c4, k, c.c4_duration, false);
      push_free(c.free_between_duration);
    }
    push(State::c1, k, c.c1_duration, c.spin_in_c1);
    push(State::c2, k, c.c2_duration, true);
    push(State::c23, k, c.c23_duration, true);
  }
  push_free(c.free_end_duration);

  // Its own stream, apart from the sensor noise's mt19937_64(seed), so that
  // imperfections do not change the noise and vice versa.
  std::mt19937_64 rng(c.seed ^ 0x9e3779b97f4a7c15ULL);
  for (Phase& ph : phases_)
    if (ph.state != State::free)
      ph.imperfections = draw_imperfections(c, ph.state, ph.duration, rng);

  // Free phases join their neighbours' exact end and start poses.
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    Phase& ph = phases_[i];
    if (ph.state != State::free) continue;
    ph.free.duration = ph.duration;
    ph.free.lift = c.free_lift;
    ph.free.wobble = c.free_wobble;
    if (i + 1 < phases_.size()) ph.free.to = pose(i + 1, 0.0);
    if (i > 0) ph.free.from = pose(i - 1, phases_[i - 1].duration);
    if (i == 0) ph.free.from = retreat(c, ph.free.to);
    if (i + 1 == phases_.size()) ph.free.to = retreat(c, ph.free.from);
  }
}

double Timeline::duration() const {
  return phases_.empty() ? 0.0 : phases_.back().t_begin + phases_.back().duration;
}

Pose Timeline::pose(std::size_t i, double tau) const {
  const Phase& ph = phases_.at(i);
  tau = std::clamp(tau, 0.0, ph.duration);
  const double phi = ph.phi_begin + (ph.spinning ? config_.spin_rate * tau : 0.0);
  if (ph.state == State::free) return ph.free.at(tau);
  const InsertionGeometry& ins = insertions_.at(ph.insertion);
  Pose pose;
  switch (ph.state) {
    case State::c1:
      pose = c1_pose(config_, ins, tau, phi);
      break;
    case State::c2:
      pose = c2_pose(config_, ins, tau, phi, ph.imperfections);
      break;
    case State::c4:
      pose = c4_pose(config_, ins, tau, phi);
      break;
    default:
      pose = c23_pose(config_, ins, tau, phi);
      break;
  }
  const PhaseImperfections& imp = ph.imperfections;
  pose.p += penetration_depth(config_, imp, tau, ph.duration) *
                pressing_direction(ph.state, pose.R, ins.approach) +
            bounce_lift(config_, imp, tau) * Eigen::Vector3d::UnitZ();
  return pose;
}

bool Timeline::in_bounce(std::size_t i, double tau) const {
  return sim::in_bounce(phases_.at(i).imperfections, tau);
}

}  // namespace contactid::sim
