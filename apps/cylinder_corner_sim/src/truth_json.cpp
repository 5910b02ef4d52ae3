// The truth file of the cylinder-on-a-box generator.
#include "contactid/cylsim/cylinder_sim.hpp"

namespace contactid::cylsim {

nlohmann::json truth_to_json(const CylinderSimResult& result) {
  using nlohmann::json;
  const CylinderSimConfig& c = result.config;
  json segments = json::array();
  for (const TruthSegment& s : result.segments)
    segments.push_back({{"state", s.state},
                        {"t_begin", s.t_begin},
                        {"t_end", s.t_end},
                        {"first_index", s.first},
                        {"last_index", s.last}});
  return json{
      {"task", "cylinder_corner"},
      {"parameters",
       {{"corner_x", c.corner.x()},
        {"corner_y", c.corner.y()},
        {"corner_z", c.corner.z()},
        {"cylinder_radius", c.cylinder_radius}}},
      {"segments", segments},
      {"samples", result.noisy.size()},
      {"config",
       {{"rate", c.rate},
        {"position_noise", c.position_noise},
        {"orientation_noise", c.orientation_noise},
        {"seed", c.seed},
        {"free_duration", c.free_duration},
        {"corner_duration", c.corner_duration},
        {"edge_duration", c.edge_duration},
        {"grasp_offset", c.grasp_offset},
        {"pivot_amplitude", c.pivot_amplitude},
        {"edge_tilt", c.edge_tilt},
        {"edge_rock_amplitude", c.edge_rock_amplitude},
        {"edge_swing_amplitude", c.edge_swing_amplitude},
        {"axial_slide", c.axial_slide},
        {"edge_slide", c.edge_slide},
        {"lift", c.lift}}},
  };
}

}  // namespace contactid::cylsim
