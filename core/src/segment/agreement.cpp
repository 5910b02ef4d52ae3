#include "contactid/segment/agreement.hpp"

#include <cstdlib>
#include <stdexcept>

namespace contactid {
namespace {

struct Change {
  std::size_t sample;
  std::string from, to;
};

std::vector<Change> changes(const std::vector<std::string>& states) {
  std::vector<Change> out;
  for (std::size_t i = 1; i < states.size(); ++i)
    if (states[i] != states[i - 1]) out.push_back({i, states[i - 1], states[i]});
  return out;
}

}  // namespace

double Agreement::fraction_over(const std::set<std::string>& labels) const {
  std::size_t total = 0, same = 0;
  for (const auto& [manual, row] : confusion) {
    if (!labels.count(manual)) continue;
    for (const auto& [automatic, count] : row) {
      total += count;
      if (automatic == manual) same += count;
    }
  }
  return total ? double(same) / double(total) : 0.0;
}

std::optional<long> Agreement::worst_offset() const {
  long worst = 0;
  for (const auto& b : boundaries) {
    if (!b.offset) return std::nullopt;
    worst = std::max(worst, std::labs(*b.offset));
  }
  return worst;
}

Agreement compare_segmentations(const std::vector<std::vector<std::string>>& automatic,
                                const std::vector<std::vector<std::string>>& manual) {
  if (automatic.size() != manual.size())
    throw std::invalid_argument("compare_segmentations: different numbers of inputs");
  Agreement a;
  for (std::size_t k = 0; k < manual.size(); ++k) {
    if (automatic[k].size() != manual[k].size())
      throw std::invalid_argument("compare_segmentations: different numbers of samples");
    for (std::size_t i = 0; i < manual[k].size(); ++i) {
      ++a.samples;
      a.agreeing += automatic[k][i] == manual[k][i];
      ++a.confusion[manual[k][i]][automatic[k][i]];
    }
    // A manual boundary is matched to the nearest automatic change between the
    // same two states that lies closer to it than to its manual neighbours.
    const auto truth = changes(manual[k]), found = changes(automatic[k]);
    for (std::size_t b = 0; b < truth.size(); ++b) {
      const long here = static_cast<long>(truth[b].sample);
      const long lo = b > 0 ? (static_cast<long>(truth[b - 1].sample) + here) / 2 : 0;
      const long hi = b + 1 < truth.size() ? (static_cast<long>(truth[b + 1].sample) + here) / 2
                                           : static_cast<long>(manual[k].size());
      BoundaryOffset off{k, truth[b].sample, truth[b].from, truth[b].to, std::nullopt};
      for (const auto& c : found) {
        const long at = static_cast<long>(c.sample);
        if (c.from != truth[b].from || c.to != truth[b].to || at < lo || at > hi) continue;
        if (!off.offset || std::labs(at - here) < std::labs(*off.offset)) off.offset = at - here;
      }
      a.boundaries.push_back(off);
    }
  }
  return a;
}

}  // namespace contactid
