// Long streams of real peg-in-hole constraint rows for the moving-window
// test and benchmarks: a few noisy simulated logs (different seeds, so
// different noise, headings and run lengths) joined end to end, and a
// sample-indexed view that repeats them as often as a stream needs.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "contactid/segment/state_rows.hpp"
#include "contactid/segment/state_scores.hpp"
#include "contactid/sim/simulate.hpp"
#include "noisy_insertion.hpp"

namespace contactid::test {

/// Noisy simulated insertions (the segmentation tests' noise levels) at `rate` Hz.
inline std::vector<PoseMatrix> simulated_log(std::uint64_t seed, int insertions,
                                             double rate = 50.0) {
  sim::SimConfig c = noisy_insertion(seed, insertions, rate);
  c.heading = 0.3 * static_cast<double>(seed);
  return to_matrices(sim::simulate(c).trajectory);
}

/// Every state's peg radius, peg length and surface height held at the
/// simulator's defaults (the truth of simulated_log) with a 0.1 mm std: a
/// stream whose globals are known, as with --prior.
inline void hold_peg_at_truth(std::vector<FixedValues>& fixed) {
  const sim::SimConfig truth;
  const std::map<std::string, double> values = {{"peg_radius", truth.peg_radius},
                                                {"peg_length", truth.peg_length},
                                                {"surface_height", truth.surface_height}};
  for (auto& f : fixed)
    for (const auto& [name, v] : values) {
      f.values[name] = v;
      f.covariance[name][name] = 1e-8;
    }
}

/// `logs` logs of `insertions` insertions each, seeds 1.., one after the other.
inline std::vector<PoseMatrix> joined_logs(int logs, int insertions, double rate = 50.0) {
  std::vector<PoseMatrix> poses;
  for (int k = 1; k <= logs; ++k) {
    const auto log = simulated_log(static_cast<std::uint64_t>(k), insertions, rate);
    poses.insert(poses.end(), log.begin(), log.end());
  }
  return poses;
}

/// Sample s of an endless stream is sample s mod samples() of `rows`.
class CyclicRows {
 public:
  explicit CyclicRows(StateRows rows) : rows_(std::move(rows)) {}
  const StateRows& rows() const { return rows_; }
  std::size_t period() const { return rows_.samples(); }
  Eigen::Index first_row(std::size_t s) const { return rows_.offset[s % period()]; }
  Eigen::Index row_count(std::size_t s) const { return rows_.rows_of(s % period()); }
  auto A(std::size_t s) const { return rows_.A.middleRows(first_row(s), row_count(s)); }
  auto b(std::size_t s) const { return rows_.b.segment(first_row(s), row_count(s)); }
  std::span<const int> kinds(std::size_t s) const {
    return std::span<const int>(rows_.row_kind)
        .subspan(static_cast<std::size_t>(first_row(s)), static_cast<std::size_t>(row_count(s)));
  }

  /// Rows of samples [first, first + count) gathered into one block, with their kinds.
  void gather(std::size_t first, std::size_t count, Eigen::MatrixXd& A, Eigen::VectorXd& b,
              std::vector<int>& kinds) const {
    Eigen::Index m = 0;
    for (std::size_t s = first; s < first + count; ++s) m += row_count(s);
    A.resize(m, rows_.A.cols());
    b.resize(m);
    kinds.clear();
    Eigen::Index at = 0;
    for (std::size_t s = first; s < first + count; ++s) {
      const Eigen::Index r = row_count(s);
      A.middleRows(at, r) = this->A(s);
      b.segment(at, r) = this->b(s);
      const auto k = this->kinds(s);
      kinds.insert(kinds.end(), k.begin(), k.end());
      at += r;
    }
  }

 private:
  StateRows rows_;
};

}  // namespace contactid::test
