#include <string>

#include "contactid/sim/simulate.hpp"

namespace contactid::sim {

nlohmann::json config_to_json(const SimConfig& c) {
  nlohmann::json out{
      {"seed", c.seed},
      {"insertions", c.insertions},
      {"rocking_cycles", c.rocking_cycles},
      {"c1_heading_cycles", c.c1_heading_cycles},
      {"c2_heading_cycles", c.c2_heading_cycles},
      {"spin_in_c1", c.spin_in_c1},
      {"exact_rim_tangency", c.exact_rim_tangency},
  };
  for (const RealSetting& setting : real_settings()) out[setting.name] = c.*setting.member;
  return out;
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
