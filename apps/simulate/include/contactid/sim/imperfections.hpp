// What separates a real teleoperated insertion from the exact kinematics of
// contact_phases.cpp (issue 10): compliant contacts that the peg presses into
// by a few micrometres, short bounces where the contact is lost, and an
// operator who lets the c2 rim contact slide instead of pivoting about it.
// Each is drawn per contact phase from its own random stream, so that turning
// one on changes neither the exact motion elsewhere nor the sensor noise.
#pragma once

#include <Eigen/Core>
#include <array>
#include <random>
#include <vector>

#include "contactid/sim/config.hpp"

namespace contactid::sim {

enum class State;

/// A lift-off inside one contact phase, in the phase's time tau.
struct Bounce {
  double tau_begin = 0.0;  ///< s
  double duration = 0.0;   ///< s
};

struct PhaseImperfections {
  /// Phases of the penetration's three sinusoids (0.5, 1.3 and 2.9 Hz).
  std::array<double, 3> compliance_phase{};
  std::vector<Bounce> bounces;  ///< c1 and c2 only, sorted, apart from the phase ends
  double rim_slip = 0.0;        ///< signed peak slide of the c2 rim contact along the rim, m
};

/// Draws one contact phase's imperfections; `rng` is the imperfections' own stream.
PhaseImperfections draw_imperfections(const SimConfig& config, State state, double duration,
                                      std::mt19937_64& rng);

/// Depth the peg presses into its contacts at tau, in [0, compliance]. It
/// rises from 0 over the first 30 ms of the phase and falls back over the
/// last 30 ms, so the pose stays continuous where the contact normals change,
/// and it vanishes while a bounce lifts the peg off.
double penetration_depth(const SimConfig& config, const PhaseImperfections& phase, double tau,
                         double duration);

/// Height a bounce lifts the peg at tau: bounce_height sin^2 over the bounce, 0 outside.
double bounce_lift(const SimConfig& config, const PhaseImperfections& phase, double tau);

/// True strictly inside a bounce: the contact is lost and the sample is labelled free.
bool in_bounce(const PhaseImperfections& phase, double tau);

/// Unit direction the peg moves when it presses into the contacts of `state`
/// at orientation R: -z into the surface (c1); the peg side's outward normal
/// at the near rim contact, R m_low (c2); the normalised sum of that and the
/// far wall's outward normal `approach` (c23).
Eigen::Vector3d pressing_direction(State state, const Eigen::Matrix3d& R,
                                   const Eigen::Vector3d& approach);

/// Angle (rad) by which the c2 rim contact has slid along the rim at x = tau /
/// duration: (rim_slip / R_h) sin^2(pi x), out and back, 0 at both ends.
double rim_slip_angle(const SimConfig& config, const PhaseImperfections& phase, double x);

}  // namespace contactid::sim
