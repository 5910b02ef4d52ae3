#include "contactid/segment/pose_outliers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contactid/parallel/parallel_for.hpp"
#include "pose_prediction.hpp"

namespace contactid {
namespace {

constexpr std::size_t kNeighbourReach = 12;  // as far as a prediction looks (pose_prediction)
constexpr std::size_t kMaxRounds = 100;      // a guard: rounds end when nothing is flagged

double distance(const segment_detail::PredictionError& e, const PoseNoise& noise) {
  return std::sqrt(e.position.squaredNorm() / (noise.position_std * noise.position_std) +
                   e.orientation.squaredNorm() / (noise.orientation_std * noise.orientation_std));
}

// Distance of sample c from the prediction that explains it best (both
// sides together, or either side alone): a glitch is far from all of them; a
// change of speed (a contact made, an impact) is not far from the side it
// continues. NaN where no prediction is possible.
double best_distance(const std::vector<PoseMatrix>& poses, std::size_t c, const PoseNoise& noise) {
  using segment_detail::Neighbours;
  double d = std::numeric_limits<double>::quiet_NaN();
  for (Neighbours n : {Neighbours::any_side, Neighbours::before, Neighbours::after})
    if (const auto e = segment_detail::prediction_error(poses, c, n))
      d = std::isnan(d) ? distance(*e, noise) : std::min(d, distance(*e, noise));
  return d;
}

// A glitch pulls the predictions of its neighbours too (at the ends of a
// log, where they are extrapolations, further than itself), so a candidate
// is confirmed only if it stays beyond the threshold with the other
// candidates near it left out.
std::vector<std::size_t> confirmed(std::vector<PoseMatrix>& poses,
                                   const std::vector<std::size_t>& candidates,
                                   const PoseNoise& noise, double threshold) {
  std::vector<std::size_t> out;
  for (std::size_t c : candidates) {
    std::vector<std::size_t> hidden;
    for (std::size_t j : candidates)
      if (j != c && (j > c ? j - c : c - j) <= kNeighbourReach) hidden.push_back(j);
    for (std::size_t j : hidden) poses[j].excluded = true;
    const double d = best_distance(poses, c, noise);
    for (std::size_t j : hidden) poses[j].excluded = false;
    if (d > threshold) out.push_back(c);
  }
  return out;
}

}  // namespace

OutlierScreen screen_pose_outliers(std::vector<std::vector<PoseMatrix>>& inputs,
                                   const std::optional<PoseNoise>& configured, double threshold,
                                   unsigned threads) {
  OutlierScreen screen;
  screen.threshold = threshold;
  for (const auto& p : inputs) screen.samples += p.size();
  screen.noise_estimated = !configured.has_value();
  screen.noise = configured ? *configured : estimate_pose_noise(inputs, threads);
  if (threshold <= 0.0) return screen;
  // Exact data (zero noise) has no scale to measure a glitch against.
  if (!(screen.noise.position_std > 0.0) || !(screen.noise.orientation_std > 0.0)) return screen;

  for (std::size_t round = 0; round < kMaxRounds; ++round) {
    bool flagged = false;
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      auto& poses = inputs[k];
      std::vector<std::size_t> candidates;
      std::vector<double> d(poses.size(), 0.0);
      parallel_for_chunks(poses.size(), segment_detail::kPredictionsPerChunk, threads,
                          [&](std::size_t begin, std::size_t end) {
                            for (std::size_t c = begin; c < end; ++c)
                              if (!poses[c].excluded) d[c] = best_distance(poses, c, screen.noise);
                          });
      for (std::size_t c = 0; c < poses.size(); ++c)
        if (!poses[c].excluded && d[c] > threshold) candidates.push_back(c);
      const std::vector<std::size_t> now = confirmed(poses, candidates, screen.noise, threshold);
      for (std::size_t c : now) {
        poses[c].excluded = true;
        screen.outliers.push_back(PoseOutlier{k, c, d[c]});
      }
      flagged = flagged || !now.empty();
    }
    if (!flagged) break;
    if (!configured) {
      const PoseNoise again = estimate_pose_noise(inputs, threads);
      if (again.samples > 0) screen.noise = again;
    }
  }
  std::sort(screen.outliers.begin(), screen.outliers.end(),
            [](const PoseOutlier& a, const PoseOutlier& b) {
              return a.input != b.input ? a.input < b.input : a.sample < b.sample;
            });
  return screen;
}

}  // namespace contactid
