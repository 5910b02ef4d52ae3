#include "contactid/estimate/segments.hpp"

#include "contactid/errors.hpp"

namespace contactid {

std::vector<Segment> segments_from_states(std::size_t input, const Trajectory& trajectory,
                                          const std::vector<std::string>& states) {
  std::vector<Segment> out;
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (out.empty() || out.back().state != states[i] || out.back().input != input) {
      out.push_back(
          Segment{input, states[i], i, i, trajectory.samples[i].t, trajectory.samples[i].t});
    } else {
      out.back().last = i;
      out.back().t_end = trajectory.samples[i].t;
    }
  }
  return out;
}

std::vector<Segment> segments_from_labels(const std::vector<Trajectory>& inputs) {
  std::vector<Segment> out;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (!inputs[k].has_labels())
      throw InputError(inputs[k].source, 1, "--use-labels needs a 'label' column");
    auto segs = segments_from_states(k, inputs[k], inputs[k].labels);
    out.insert(out.end(), segs.begin(), segs.end());
  }
  return out;
}

}  // namespace contactid
