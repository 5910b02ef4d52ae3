// Runs estimate_segments on a simulated log segmented by its true labels,
// with the tangency peg-in-hole network.
#pragma once

#include "contactid/estimate/labelled_estimation.hpp"
#include "peg_support.hpp"

namespace contactid::test {

inline const std::vector<StateModel>& tangent_states() {
  static const std::vector<StateModel> states{c1_tangent(), c2_tangent(), c3_tangent(),
                                              c23_tangent()};
  return states;
}

inline EstimationOptions labelled_options(std::size_t window = 0) {
  EstimationOptions o;
  o.window = window;
  o.solve.estimator = Estimator::iv;  // the task default
  o.circle_center_x = "hole_center_x";
  o.circle_center_y = "hole_center_y";
  o.circle_radius = "hole_radius";
  return o;
}

inline EstimationResult estimate_labelled(const std::vector<Trajectory>& inputs,
                                          const EstimationOptions& options) {
  std::vector<std::vector<PoseMatrix>> poses;
  for (const auto& t : inputs) poses.push_back(to_matrices(t));
  return estimate_segments(tangent_states(), poses, segments_from_labels(inputs), options);
}

}  // namespace contactid::test
