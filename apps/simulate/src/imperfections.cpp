#include "contactid/sim/imperfections.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "contactid/sim/peg_kinematics.hpp"
#include "contactid/sim/timeline.hpp"

namespace contactid::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::array<double, 3> kComplianceHz = {0.5, 1.3, 2.9};
// Penetration ramps in and out over this long at each end of a contact phase.
constexpr double kRampSeconds = 0.03;
// Bounces keep this far from the phase ends, so phase boundaries stay where
// the exact kinematics put them.
constexpr double kBounceMargin = 0.1;

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// sin^2 shape of the bounce containing tau (0 outside any).
double bounce_shape(const PhaseImperfections& phase, double tau) {
  for (const Bounce& b : phase.bounces) {
    const double x = (tau - b.tau_begin) / b.duration;
    if (x > 0.0 && x < 1.0) {
      const double s = std::sin(std::numbers::pi * x);
      return s * s;
    }
  }
  return 0.0;
}

std::vector<Bounce> draw_bounces(const SimConfig& c, double duration, std::mt19937_64& rng) {
  std::vector<Bounce> out;
  const double room = duration - 2.0 * kBounceMargin - c.bounce_duration;
  if (c.bounce_rate <= 0.0 || room <= 0.0) return out;
  std::poisson_distribution<int> count(c.bounce_rate * duration);
  std::uniform_real_distribution<double> start(kBounceMargin, kBounceMargin + room);
  std::vector<double> starts(static_cast<std::size_t>(count(rng)));
  for (double& s : starts) s = start(rng);
  std::sort(starts.begin(), starts.end());
  // Overlapping draws would be one longer bounce: keep one bounce's length of
  // contact between two.
  for (double s : starts)
    if (out.empty() || s >= out.back().tau_begin + 2.0 * c.bounce_duration)
      out.push_back(Bounce{s, c.bounce_duration});
  return out;
}

}  // namespace

PhaseImperfections draw_imperfections(const SimConfig& c, State state, double duration,
                                      std::mt19937_64& rng) {
  PhaseImperfections out;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Every draw is made whatever is switched on, so one setting does not move
  // another's random stream.
  for (double& phase : out.compliance_phase) phase = kTwoPi * unit(rng);
  const double slip_size = 0.5 + 0.5 * unit(rng);
  const double slip_sign = unit(rng) < 0.5 ? -1.0 : 1.0;
  if (state == State::c2) out.rim_slip = slip_sign * slip_size * c.rim_slip;
  std::vector<Bounce> bounces = draw_bounces(c, duration, rng);
  if (state == State::c1 || state == State::c2) out.bounces = std::move(bounces);
  return out;
}

double penetration_depth(const SimConfig& c, const PhaseImperfections& phase, double tau,
                         double duration) {
  if (c.compliance <= 0.0) return 0.0;
  double wave = 0.0;
  for (std::size_t k = 0; k < kComplianceHz.size(); ++k)
    wave += std::sin(kTwoPi * kComplianceHz[k] * tau + phase.compliance_phase[k]);
  const double level = 0.5 + wave / (2.0 * static_cast<double>(kComplianceHz.size()));
  const double ramp = smoothstep(std::min(tau, duration - tau) / kRampSeconds);
  return c.compliance * level * ramp * (1.0 - bounce_shape(phase, tau));
}

double bounce_lift(const SimConfig& c, const PhaseImperfections& phase, double tau) {
  return c.bounce_height * bounce_shape(phase, tau);
}

bool in_bounce(const PhaseImperfections& phase, double tau) {
  return std::any_of(phase.bounces.begin(), phase.bounces.end(), [&](const Bounce& b) {
    return tau > b.tau_begin && tau < b.tau_begin + b.duration;
  });
}

Eigen::Vector3d pressing_direction(State state, const Eigen::Matrix3d& R,
                                   const Eigen::Vector3d& approach) {
  switch (state) {
    case State::c1:
    case State::c4:  // the tip rim pressed down onto the hole rim's edge
      return -Eigen::Vector3d::UnitZ();
    case State::c2:
      return R * lowest_rim_direction(R);
    case State::c23:
      return (R * lowest_rim_direction(R) + approach).normalized();
    case State::free:
      break;
  }
  return Eigen::Vector3d::Zero();
}

double rim_slip_angle(const SimConfig& c, const PhaseImperfections& phase, double x) {
  const double s = std::sin(std::numbers::pi * std::clamp(x, 0.0, 1.0));
  return phase.rim_slip / c.hole_radius * s * s;
}

}  // namespace contactid::sim
