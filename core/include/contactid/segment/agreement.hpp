// Automatic against manual segmentation (paper Fig. 9): per-sample agreement,
// the confusion matrix, and how far each manual boundary is from the
// automatic one.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace contactid {

struct BoundaryOffset {
  std::size_t input = 0;
  std::size_t sample = 0;  ///< first sample of the new state in the manual segmentation
  std::string from, to;
  /// Automatic boundary minus manual boundary, in samples; nullopt when no
  /// automatic change from `from` to `to` lies between the neighbouring
  /// manual boundaries.
  std::optional<long> offset;
};

struct Agreement {
  std::size_t samples = 0;
  std::size_t agreeing = 0;
  /// confusion[manual][automatic] = samples.
  std::map<std::string, std::map<std::string, std::size_t>> confusion;
  std::vector<BoundaryOffset> boundaries;

  double fraction() const { return samples ? double(agreeing) / double(samples) : 0.0; }
  /// Agreement over the samples whose manual label is one of `labels`.
  double fraction_over(const std::set<std::string>& labels) const;
  /// Largest |offset| over matched boundaries; nullopt when one is unmatched.
  std::optional<long> worst_offset() const;
};

/// `automatic` and `manual` hold one state per sample for every input (same lengths).
Agreement compare_segmentations(const std::vector<std::vector<std::string>>& automatic,
                                const std::vector<std::vector<std::string>>& manual);

}  // namespace contactid
