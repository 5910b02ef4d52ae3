// Simulated insertions, their two-pass estimate from the true labels, and
// its refinement: what the refinement tests share.
#pragma once

#include <string>
#include <vector>

#include "contactid/refine/refinement.hpp"
#include "labelled_run.hpp"

namespace contactid::test {

inline const std::vector<std::string>& peg_parameters() {
  static const std::vector<std::string> names{"peg_radius",    "peg_length",    "surface_height",
                                              "hole_center_x", "hole_center_y", "hole_radius"};
  return names;
}

inline RefinementOptions refinement_options() {
  RefinementOptions o;
  o.circle_center_x = "hole_center_x";
  o.circle_center_y = "hole_center_y";
  o.circle_radius = "hole_radius";
  return o;
}

/// The default insertions (three unless said) with exact poses.
inline sim::SimConfig exact_config(int insertions = 3) {
  sim::SimConfig c;
  c.position_noise = 0.0;
  c.orientation_noise = 0.0;
  c.insertions = insertions;
  return c;
}

/// A noise model for exact data. There it only weights the rows, in the
/// ratio of its position to its orientation std (the default's). Its size
/// matters through the rows' noise shift (a correction of order so^2 for
/// noise that is not there), which at 1.7e-8 rad is ~1e-16 m.
inline PoseNoise small_noise() { return PoseNoise{1e-9, 1e-9 * 17.453292519943295, 0}; }

/// The simulator's default noise (0.05 mm, 0.05 deg), as the noise model.
inline PoseNoise default_noise() { return PoseNoise{0.05e-3, 0.05 * sim::kDeg, 0}; }

struct RefinedRun {
  sim::SimResult sim;
  EstimationResult two_pass;
  RefinementResult refined;
};

inline RefinedRun refined_run(const sim::SimConfig& config, const PoseNoise& noise,
                              const RefinementOptions& options = refinement_options()) {
  RefinedRun run{sim::simulate(config), {}, {}};
  run.two_pass = estimate_labelled({run.sim.trajectory}, labelled_options());
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(run.sim.trajectory)};
  run.refined = refine(tangent_states(), poses, run.two_pass, noise, options);
  return run;
}

/// The same run refined once more with other options (same log, same start).
inline RefinementResult refined_again(const RefinedRun& run, const PoseNoise& noise,
                                      const RefinementOptions& options) {
  const std::vector<std::vector<PoseMatrix>> poses{to_matrices(run.sim.trajectory)};
  return refine(tangent_states(), poses, run.two_pass, noise, options);
}

}  // namespace contactid::test
