#include "contactid/sim/config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "contactid/errors.hpp"
#include "contactid/sim/peg_kinematics.hpp"

namespace contactid::sim {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

class Checker {
 public:
  void finite(const char* name, double v) {
    if (!std::isfinite(v)) add(name, fmt(v) + " must be a finite number");
  }
  void positive(const char* name, double v) {
    if (!(v > 0.0)) add(name, fmt(v) + " must be > 0");
  }
  void non_negative(const char* name, double v) {
    if (!(v >= 0.0)) add(name, fmt(v) + " must be >= 0");
  }
  void non_negative(const char* name, int v) {
    if (v < 0) add(name, std::to_string(v) + " must be >= 0");
  }
  // A phase must hold at least one sample, else its label never appears.
  void phase(const char* name, double duration, double rate, bool may_be_zero) {
    if (may_be_zero && duration == 0.0) return;
    if (!(duration > 0.0)) {
      add(name, fmt(duration) + (may_be_zero ? " must be 0 or > 0 s" : " must be > 0 s"));
    } else if (rate > 0.0 && duration * rate < 1.0 - 1e-9) {
      add(name, fmt(duration) + " s holds no sample at " + fmt(rate) + " Hz (need >= 1/rate)");
    }
  }
  void add(const char* name, const std::string& rule) {
    errors.push_back(std::string(name) + ": " + rule);
  }

  std::vector<std::string> errors;
};

// The probe's one-point contact needs the lowest rim point below the surface
// but above the tip rim's level diameter (so that the chord between the
// crossings has the lowest point on the hole's side), and the chord
// off-centre and short enough to fit in the hole.
void c4_errors(const SimConfig& c, Checker& k) {
  const double half_pi = std::numbers::pi / 2;
  const double lo = c.c4_tilt - std::abs(c.c4_rocking_amplitude);
  const double hi = c.c4_tilt + std::abs(c.c4_rocking_amplitude);
  if (!(lo > 0.0 && hi < half_pi)) {
    k.add("c4_tilt", "c4_tilt +- c4_rocking_amplitude = [" + fmt(lo / kDeg) + ", " +
                         fmt(hi / kDeg) + "] deg must lie inside (0, 90) deg");
    return;
  }
  const double shallowest = c.c4_depth - std::abs(c.c4_depth_amplitude);
  const double deepest = c.c4_depth + std::abs(c.c4_depth_amplitude);
  if (!(shallowest > 0.0 && deepest < c.peg_radius * std::sin(lo))) {
    k.add("c4_depth", "c4_depth +- c4_depth_amplitude = [" + fmt(shallowest) + ", " + fmt(deepest) +
                          "] m must lie inside (0, r sin(c4 tilt)) = (0, " +
                          fmt(c.peg_radius * std::sin(lo)) + ")");
    return;
  }
  const double nearest = c.c4_lateral - std::abs(c.c4_lateral_amplitude);
  const double farthest = c.c4_lateral + std::abs(c.c4_lateral_amplitude) + max_c4_half_chord(c);
  if (!(nearest > 0.0)) {
    k.add("c4_lateral", "c4_lateral - |c4_lateral_amplitude| = " + fmt(nearest) +
                            " m must be > 0 (at 0 the tip rim would touch the hole rim twice)");
  } else if (!(farthest < c.hole_radius)) {
    k.add("c4_lateral", "c4_lateral + |c4_lateral_amplitude| + the largest half chord = " +
                            fmt(farthest) + " m must be below hole_radius " + fmt(c.hole_radius));
  }
}

}  // namespace

double max_c4_half_chord(const SimConfig& c) {
  const double s = std::sin(c.c4_tilt - std::abs(c.c4_rocking_amplitude));
  const double cos_half = 1.0 - (c.c4_depth + std::abs(c.c4_depth_amplitude)) / (c.peg_radius * s);
  return c.peg_radius * std::sqrt(std::max(0.0, 1.0 - cos_half * cos_half));
}

double effective_c23_start_tilt(const SimConfig& c) {
  return std::min(c.c23_start_tilt, 0.9 * max_c23_tilt(c.peg_radius, c.hole_radius));
}

double effective_c2_heading_amplitude(const SimConfig& c) {
  return std::min(std::abs(c.c2_heading_amplitude),
                  0.9 * max_c23_tilt(c.peg_radius, c.hole_radius));
}

double max_rim_slip(const SimConfig& c) {
  const double turn =
      0.9 * max_c23_tilt(c.peg_radius, c.hole_radius) - effective_c2_heading_amplitude(c);
  return std::max(0.0, turn) * c.hole_radius;
}

std::span<const RealSetting> real_settings() {
  static const RealSetting all[] = {
      {"peg_radius", &SimConfig::peg_radius},
      {"peg_length", &SimConfig::peg_length},
      {"surface_height", &SimConfig::surface_height},
      {"hole_center_x", &SimConfig::hole_center_x},
      {"hole_center_y", &SimConfig::hole_center_y},
      {"hole_radius", &SimConfig::hole_radius},
      {"rate", &SimConfig::rate},
      {"position_noise", &SimConfig::position_noise},
      {"orientation_noise", &SimConfig::orientation_noise},
      {"heading", &SimConfig::heading},
      {"heading_step", &SimConfig::heading_step},
      {"c1_duration", &SimConfig::c1_duration},
      {"tilt", &SimConfig::tilt},
      {"rocking_amplitude", &SimConfig::rocking_amplitude},
      {"c1_heading_amplitude", &SimConfig::c1_heading_amplitude},
      {"approach_distance", &SimConfig::approach_distance},
      {"lateral_wiggle", &SimConfig::lateral_wiggle},
      {"c2_duration", &SimConfig::c2_duration},
      {"c2_heading_amplitude", &SimConfig::c2_heading_amplitude},
      {"c23_duration", &SimConfig::c23_duration},
      {"c23_start_tilt", &SimConfig::c23_start_tilt},
      {"end_tilt", &SimConfig::end_tilt},
      {"c4_duration", &SimConfig::c4_duration},
      {"c4_tilt", &SimConfig::c4_tilt},
      {"c4_rocking_amplitude", &SimConfig::c4_rocking_amplitude},
      {"c4_heading_amplitude", &SimConfig::c4_heading_amplitude},
      {"c4_depth", &SimConfig::c4_depth},
      {"c4_depth_amplitude", &SimConfig::c4_depth_amplitude},
      {"c4_lateral", &SimConfig::c4_lateral},
      {"c4_lateral_amplitude", &SimConfig::c4_lateral_amplitude},
      {"free_start_duration", &SimConfig::free_start_duration},
      {"free_between_duration", &SimConfig::free_between_duration},
      {"free_end_duration", &SimConfig::free_end_duration},
      {"free_lift", &SimConfig::free_lift},
      {"free_wobble", &SimConfig::free_wobble},
      {"retreat_height", &SimConfig::retreat_height},
      {"retreat_tilt", &SimConfig::retreat_tilt},
      {"spin_rate", &SimConfig::spin_rate},
      {"compliance", &SimConfig::compliance},
      {"bounce_rate", &SimConfig::bounce_rate},
      {"bounce_duration", &SimConfig::bounce_duration},
      {"bounce_height", &SimConfig::bounce_height},
      {"rim_slip", &SimConfig::rim_slip},
      {"hole_tilt_x", &SimConfig::hole_tilt_x},
      {"hole_tilt_y", &SimConfig::hole_tilt_y},
      {"grasp_tilt_x", &SimConfig::grasp_tilt_x},
      {"grasp_tilt_y", &SimConfig::grasp_tilt_y},
  };
  return all;
}

std::vector<std::string> config_errors(const SimConfig& c) {
  Checker k;
  for (const RealSetting& setting : real_settings()) k.finite(setting.name, c.*setting.member);
  if (!k.errors.empty()) return k.errors;  // the rules below assume finite values

  k.positive("peg_radius", c.peg_radius);
  k.positive("peg_length", c.peg_length);
  if (!(c.hole_radius > c.peg_radius)) {
    k.add("hole_radius", fmt(c.hole_radius) + " must exceed peg_radius " + fmt(c.peg_radius));
  }
  if (!(c.rate > 0.0 && c.rate <= kMaxRate)) {
    k.add("rate", fmt(c.rate) + " must be in (0, " + fmt(kMaxRate) + "] Hz");
  }
  k.non_negative("position_noise", c.position_noise);
  k.non_negative("orientation_noise", c.orientation_noise);
  if (c.insertions < 1) k.add("insertions", std::to_string(c.insertions) + " must be >= 1");

  k.phase("c1_duration", c.c1_duration, c.rate, false);
  k.phase("c2_duration", c.c2_duration, c.rate, false);
  k.phase("c23_duration", c.c23_duration, c.rate, false);
  k.phase("free_start_duration", c.free_start_duration, c.rate, true);
  k.phase("free_between_duration", c.free_between_duration, c.rate, true);
  k.phase("free_end_duration", c.free_end_duration, c.rate, true);

  // The lowest rim point is defined only for a tilted peg, and a peg tilted
  // past horizontal would touch the surface with its body, not its rim.
  const double half_pi = std::numbers::pi / 2;
  const double lo = c.tilt - std::abs(c.rocking_amplitude);
  const double hi = c.tilt + std::abs(c.rocking_amplitude);
  if (!(lo > 0.0 && hi < half_pi)) {
    k.add("tilt", "tilt +- rocking_amplitude = [" + fmt(lo / kDeg) + ", " + fmt(hi / kDeg) +
                      "] deg must lie inside (0, 90) deg");
  }
  k.non_negative("rocking_cycles", c.rocking_cycles);
  k.non_negative("c1_heading_cycles", c.c1_heading_cycles);
  k.non_negative("c2_heading_cycles", c.c2_heading_cycles);
  k.non_negative("approach_distance", c.approach_distance);
  k.positive("c23_start_tilt", c.c23_start_tilt);
  k.positive("end_tilt", c.end_tilt);
  if (c.hole_radius > c.peg_radius && c.peg_radius > 0.0 && c.c23_start_tilt > 0.0 &&
      !(c.end_tilt < effective_c23_start_tilt(c))) {
    k.add("end_tilt", fmt(c.end_tilt / kDeg) + " deg must be below the c23 start tilt " +
                          fmt(effective_c23_start_tilt(c) / kDeg) +
                          " deg (min of c23_start_tilt and 0.9 acos(r / R_h))");
  }
  k.non_negative("free_lift", c.free_lift);
  k.phase("c4_duration", c.c4_duration, c.rate, true);
  if (c.c4_duration > 0.0) c4_errors(c, k);

  k.non_negative("compliance", c.compliance);
  k.non_negative("bounce_rate", c.bounce_rate);
  k.positive("bounce_duration", c.bounce_duration);
  k.non_negative("bounce_height", c.bounce_height);
  k.non_negative("rim_slip", c.rim_slip);
  if (c.hole_radius > c.peg_radius && c.peg_radius > 0.0 && c.rim_slip > max_rim_slip(c)) {
    k.add("rim_slip", fmt(c.rim_slip) + " m exceeds " + fmt(max_rim_slip(c)) +
                          " m: with the c2 heading amplitude the heading would turn past 0.9 "
                          "acos(r / R_h) from the contact's radius");
  }
  const std::pair<const char*, double> misalignments[] = {{"hole_tilt_x", c.hole_tilt_x},
                                                          {"hole_tilt_y", c.hole_tilt_y},
                                                          {"grasp_tilt_x", c.grasp_tilt_x},
                                                          {"grasp_tilt_y", c.grasp_tilt_y}};
  for (const auto& [name, v] : misalignments) {
    if (!(std::abs(v) <= kMaxMisalignment)) {
      k.add(name, fmt(v / kDeg) + " deg must be within +-" + fmt(kMaxMisalignment / kDeg) + " deg");
    }
  }
  return k.errors;
}

void validate(const SimConfig& config, const std::string& source) {
  const auto errors = config_errors(config);
  if (errors.empty()) return;
  std::string joined;
  for (const auto& e : errors) joined += (joined.empty() ? "" : "; ") + e;
  throw ConfigError(source, 0, joined);
}

}  // namespace contactid::sim
