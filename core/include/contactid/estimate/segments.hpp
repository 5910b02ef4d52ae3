// Segments: maximal runs of one state in one input.
#pragma once

#include <string>
#include <vector>

#include "contactid/pose.hpp"

namespace contactid {

struct Segment {
  std::size_t input = 0;  ///< index of the input trajectory
  std::string state;
  std::size_t first = 0;  ///< first sample index in the input
  std::size_t last = 0;   ///< last sample index (inclusive)
  double t_begin = 0.0;
  double t_end = 0.0;

  std::size_t size() const { return last - first + 1; }
};

/// Runs of equal per-sample states; states[i] belongs to sample i.
std::vector<Segment> segments_from_states(std::size_t input, const Trajectory& trajectory,
                                          const std::vector<std::string>& states);

/// The segments of every input's `label` column. Throws InputError naming the
/// file when an input has no label column.
std::vector<Segment> segments_from_labels(const std::vector<Trajectory>& inputs);

}  // namespace contactid
