// The steps of parse_task_config: reading the sections of the YAML tree into a
// TaskConfig (shape and value checks), then checking the network it describes
// (names, reachability). Both only record problems; the caller throws.
#pragma once

#include <set>
#include <string>

#include "contactid/task/task_config.hpp"
#include "yaml_fields.hpp"

namespace contactid::task_detail {

/// What the reading could vouch for, so that the network check does not
/// report consequences of a problem already reported (every state
/// "unreachable" because `transitions:` is missing, say).
struct ReadStatus {
  std::set<std::string> usable;       ///< sections present and of the right shape
  bool states_complete = false;       ///< states: read without any problem
  bool transitions_complete = false;  ///< transitions: read without any problem
};

ReadStatus read_task_sections(Context& ctx, const YAML::Node& root, TaskConfig& config);

void read_segmentation(Context& ctx, const Entry& section, SegmentationSettings& out);
void read_estimation(Context& ctx, const Entry& section, EstimationSettings& out);
void read_noise(Context& ctx, const Entry& section, std::optional<NoiseSettings>& out);
void read_robot(Context& ctx, const Entry& section, std::optional<RobotSettings>& out);

void check_network(ProblemList& problems, const ReadStatus& status, const TaskConfig& config);

}  // namespace contactid::task_detail
