#include <string>

#include "contactid/sim/simulate.hpp"

namespace contactid::sim {

nlohmann::json config_to_json(const SimConfig& c) {
  return nlohmann::json{
      {"peg_radius", c.peg_radius},
      {"peg_length", c.peg_length},
      {"surface_height", c.surface_height},
      {"hole_center_x", c.hole_center_x},
      {"hole_center_y", c.hole_center_y},
      {"hole_radius", c.hole_radius},
      {"rate", c.rate},
      {"position_noise", c.position_noise},
      {"orientation_noise", c.orientation_noise},
      {"seed", c.seed},
      {"insertions", c.insertions},
      {"heading", c.heading},
      {"heading_step", c.heading_step},
      {"c1_duration", c.c1_duration},
      {"tilt", c.tilt},
      {"rocking_amplitude", c.rocking_amplitude},
      {"rocking_cycles", c.rocking_cycles},
      {"c1_heading_amplitude", c.c1_heading_amplitude},
      {"c1_heading_cycles", c.c1_heading_cycles},
      {"approach_distance", c.approach_distance},
      {"lateral_wiggle", c.lateral_wiggle},
      {"c2_duration", c.c2_duration},
      {"c2_heading_amplitude", c.c2_heading_amplitude},
      {"c2_heading_cycles", c.c2_heading_cycles},
      {"c23_duration", c.c23_duration},
      {"c23_start_tilt", c.c23_start_tilt},
      {"end_tilt", c.end_tilt},
      {"c4_duration", c.c4_duration},
      {"c4_tilt", c.c4_tilt},
      {"c4_rocking_amplitude", c.c4_rocking_amplitude},
      {"c4_heading_amplitude", c.c4_heading_amplitude},
      {"c4_depth", c.c4_depth},
      {"c4_depth_amplitude", c.c4_depth_amplitude},
      {"c4_lateral", c.c4_lateral},
      {"c4_lateral_amplitude", c.c4_lateral_amplitude},
      {"free_start_duration", c.free_start_duration},
      {"free_between_duration", c.free_between_duration},
      {"free_end_duration", c.free_end_duration},
      {"free_lift", c.free_lift},
      {"free_wobble", c.free_wobble},
      {"retreat_height", c.retreat_height},
      {"retreat_tilt", c.retreat_tilt},
      {"spin_rate", c.spin_rate},
      {"spin_in_c1", c.spin_in_c1},
      {"exact_rim_tangency", c.exact_rim_tangency},
      {"compliance", c.compliance},
      {"bounce_rate", c.bounce_rate},
      {"bounce_duration", c.bounce_duration},
      {"bounce_height", c.bounce_height},
      {"rim_slip", c.rim_slip},
      {"hole_tilt_x", c.hole_tilt_x},
      {"hole_tilt_y", c.hole_tilt_y},
      {"grasp_tilt_x", c.grasp_tilt_x},
      {"grasp_tilt_y", c.grasp_tilt_y},
  };
}

nlohmann::json truth_to_json(const SimResult& result) {
  using nlohmann::json;
  const Truth& truth = result.truth;
  json parameters = json::object();
  for (const auto& [name, value] : truth.parameters) parameters[name] = value;

  json segments = json::array();
  for (const Segment& s : truth.segments) {
    segments.push_back({{"state", s.state},
                        {"insertion", s.insertion},
                        {"t_begin", s.t_begin},
                        {"t_end", s.t_end},
                        {"first_index", s.first_index},
                        {"last_index", s.last_index}});
  }

  json rim_points = json::array();
  json insertions = json::array();
  for (const InsertionGeometry& g : truth.insertions) {
    const json near = {g.near_rim.x(), g.near_rim.y()};
    const json far = {g.far_wall.x(), g.far_wall.y()};
    rim_points.push_back({{"state", "c2"}, {"insertion", g.index}, {"point", near}});
    rim_points.push_back({{"state", "c3"}, {"insertion", g.index}, {"point", far}});
    insertions.push_back(
        {{"insertion", g.index}, {"heading", g.heading}, {"near_rim", near}, {"far_wall", far}});
  }

  json bounces = json::array();
  for (const BounceTruth& b : truth.bounces) {
    bounces.push_back({{"state", b.state},
                       {"insertion", b.insertion},
                       {"t_begin", b.t_begin},
                       {"t_end", b.t_end}});
  }

  const auto& samples = result.trajectory.samples;
  return json{
      {"parameters", parameters},
      {"segments", segments},
      {"rim_points", rim_points},
      {"bounces", bounces},
      {"insertions", insertions},
      {"noise",
       {{"position_std", result.config.position_noise},
        {"orientation_std", result.config.orientation_noise}}},
      {"seed", result.config.seed},
      {"sample_count", samples.size()},
      {"duration", truth.segments.empty() ? 0.0 : truth.segments.back().t_end},
      {"effective",
       {{"c23_start_tilt", truth.c23_start_tilt},
        {"c2_heading_amplitude", truth.c2_heading_amplitude}}},
      {"config", config_to_json(result.config)},
  };
}

}  // namespace contactid::sim
