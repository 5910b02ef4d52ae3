#include "contactid/refine/tilt_search.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <stdexcept>

#include "contactid/errors.hpp"
#include "contactid/parallel/parallel_for.hpp"
#include "noise_level.hpp"
#include "tilt_model.hpp"

namespace contactid {

namespace {

// How many times the whole grid is tried again at half the step when no
// cell of it is plausible: at 1 deg, a tilt half-way between the cells can
// be too far from all of them for the rigid model (measured: 0.5 / -1.12
// deg, no circle at any cell of the 1 deg grid).
constexpr int kCoarseHalvings = 1;

Eigen::Vector3d mean_position(const std::vector<std::vector<PoseMatrix>>& poses) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (const auto& input : poses)
    for (const PoseMatrix& pose : input) {
      sum += pose.p();
      ++count;
    }
  return count ? Eigen::Vector3d(sum / static_cast<double>(count)) : sum;
}

// The pivot point's coordinates in a result, when all three have a value.
std::optional<Eigen::Vector3d> pivot_of(const EstimationResult& result,
                                        const std::array<std::string, 3>& names) {
  Eigen::Vector3d c;
  for (std::size_t a = 0; a < 3; ++a) {
    const auto it = result.parameters.find(names[a]);
    if (it == result.parameters.end()) return std::nullopt;
    c(static_cast<Eigen::Index>(a)) = it->second.value;
  }
  return c;
}

bool has_circle(const EstimationResult& result, const RefinementOptions& refinement) {
  for (const std::string* name :
       {&refinement.circle_center_x, &refinement.circle_center_y, &refinement.circle_radius})
    if (!name->empty() && !result.parameters.count(*name)) return false;
  return true;
}

struct Scored {
  TiltCell cell;
  SegmentationOutcome outcome;
};

// The rigid pipeline on the poses untilted by `angles` about `about`: any
// point will do for scoring, since turning about another point differs by a
// translation, which the rigid models' positions absorb.
Scored score_cell(const SegmentationSetup& setup, const std::vector<std::vector<PoseMatrix>>& poses,
                  const RefinementOptions& rigid, const std::array<double, 4>& angles,
                  const Eigen::Vector3d& about) {
  Scored s;
  s.cell.angles = angles;
  s.cell.log_likelihood = -std::numeric_limits<double>::infinity();
  s.cell.misfit = std::numeric_limits<double>::quiet_NaN();
  const auto untilted = untilted_poses(poses, angles, about);
  try {
    s.outcome = segment_and_estimate(setup, untilted);
  } catch (const Error& e) {
    s.cell.failure = std::string("segmentation: ") + e.what();
    return s;
  }
  s.cell.log_likelihood = s.outcome.iterations.at(s.outcome.chosen_iteration).log_likelihood;
  if (!has_circle(s.outcome.estimate, rigid)) {
    s.cell.failure = "no circle";
    return s;
  }
  try {
    const RefinementResult r =
        refine(setup.states, untilted, s.outcome.estimate, s.outcome.noise, rigid);
    if (r.dof > 0) s.cell.misfit = r.chi2 / r.dof;
    if (!r.identifiable || !r.converged)
      s.cell.failure = "rigid refinement: " + r.reason;
    else if (!r.fits)
      s.cell.failure = "rigid refinement does not fit";
    else
      s.cell.plausible = true;
  } catch (const std::invalid_argument& e) {
    s.cell.failure = std::string("rigid refinement: ") + e.what();
  }
  return s;
}

// The same cell: angles equal to a micro-radian (a grid's sums of steps
// differ in the last bits).
bool same_angles(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  for (std::size_t k = 0; k < 4; ++k)
    if (std::abs(a[k] - b[k]) >= 1e-6) return false;
  return true;
}

// Plausible beats implausible, then the likelier segmentation; ties keep
// the earlier cell, so the order of the grid decides and not the threads.
bool better(const TiltCell& a, const TiltCell& b) {
  if (a.plausible != b.plausible) return a.plausible;
  return a.log_likelihood > b.log_likelihood;
}

// The grid search of one pair of angles (first: 0 grasp, 2 environment),
// the others held at `held`.
class PairSearch {
 public:
  PairSearch(const SegmentationSetup& setup, const std::vector<std::vector<PoseMatrix>>& poses,
             const RefinementOptions& rigid, const Eigen::Vector3d& about,
             std::vector<TiltCell>& cells)
      : setup_(setup), poses_(poses), rigid_(rigid), about_(about), cells_(cells) {
    // The cells share the threads; each cell's own pipeline runs on one.
    one_thread_ = setup;
    one_thread_.estimation.threads = 1;
    // A cell's segmentation tests the rigid model at that tilt: without the
    // lift-off (docs/segmentation.md) a misfit ends a run rather than being
    // carried through it, and that is what tells a wrong tilt from the right
    // one. With it, a grasp tilt of (-0.72, -1.52) deg (seed 111 of
    // scripts/tilt_search_accuracy.py) left no cell near the truth whose
    // rigid refinement fits. The polish runs both with it and without.
    one_thread_.network.may_lift_off.clear();
    // A cell is judged by its likelihood, its rigid fit and its pivot: the
    // windows' diagnostics and per-window estimates, a fifth of a rigid
    // pipeline's time (perf, 2026-12-24), are for a report no cell has.
    one_thread_.scores.window_diagnostics = false;
    one_thread_.estimation.window = 0;
    without_lift_off_ = setup;
    without_lift_off_.network.may_lift_off.clear();
  }

  /// The setup, on every thread, with the decoder's lift-off off.
  const SegmentationSetup& without_lift_off() const { return without_lift_off_; }

  std::optional<Scored> run(std::size_t first, const std::array<double, 4>& held,
                            const TiltSearchOptions& options) {
    std::optional<Scored> best;
    const auto at = [&](double dx, double dy) {
      std::array<double, 4> a = held;
      a[first] += dx;
      a[first + 1] += dy;
      return a;
    };
    // The whole range at the step; while no cell is plausible, at half the
    // step (the cells between the ones tried), kCoarseHalvings times.
    double step = options.step;
    for (int level = 0;; ++level) {
      const int half = static_cast<int>(std::floor(options.range / step + 1e-9));
      std::vector<std::array<double, 4>> grid;
      for (int i = -half; i <= half; ++i)
        for (int j = -half; j <= half; ++j)
          if (level == 0 || i % 2 != 0 || j % 2 != 0) grid.push_back(at(i * step, j * step));
      score(grid, best);
      if (best->cell.plausible || level == kCoarseHalvings) break;
      step /= 2.0;
    }
    for (int h = 0; h < options.halvings; ++h) {
      step /= 2.0;
      const std::array<double, 4> centre = best->cell.angles;
      std::vector<std::array<double, 4>> grid;
      for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
          if (i != 0 || j != 0) {
            std::array<double, 4> a = centre;
            a[first] += i * step;
            a[first + 1] += j * step;
            grid.push_back(a);
          }
      score(grid, best);
    }
    return best;
  }

  /// A cell scored again, for its segmentation (cells_ keeps only the score).
  Scored rescore(const std::array<double, 4>& angles) const {
    return score_cell(one_thread_, poses_, rigid_, angles, about_);
  }

 private:
  // The cell of cells_ with these angles, if any.
  std::optional<std::size_t> scored_before(const std::array<double, 4>& a) const {
    for (std::size_t i = 0; i < cells_.size(); ++i)
      if (same_angles(cells_[i].angles, a)) return i;
    return std::nullopt;
  }

  // The rounds' grids overlap (measured: up to half the cells of a both-tilt
  // search had been scored before), so a cell scored before is taken from
  // cells_, not run again. Its segmentation is not kept (a cell's is as long
  // as the log): when one becomes the best and is plausible, which is all a
  // best's outcome is used for, it is run once more.
  void score(const std::vector<std::array<double, 4>>& grid, std::optional<Scored>& best) {
    std::vector<std::optional<std::size_t>> before(grid.size());
    std::vector<std::size_t> fresh;
    for (std::size_t i = 0; i < grid.size(); ++i)
      if (!(before[i] = scored_before(grid[i]))) fresh.push_back(i);
    std::vector<Scored> scored(fresh.size());
    parallel_for(fresh.size(), setup_.estimation.threads, [&](std::size_t f) {
      scored[f] = score_cell(one_thread_, poses_, rigid_, grid[fresh[f]], about_);
    });
    bool best_is_old = false;
    for (std::size_t i = 0, f = 0; i < grid.size(); ++i) {
      if (before[i]) {
        const TiltCell old = cells_[*before[i]];
        if (best && !better(old, best->cell)) continue;
        best = Scored{old, {}};
        best_is_old = true;
      } else {
        Scored& s = scored[f++];
        cells_.push_back(s.cell);
        if (best && !better(s.cell, best->cell)) continue;
        best = std::move(s);
        best_is_old = false;
      }
    }
    if (best_is_old && best->cell.plausible) best = rescore(best->cell.angles);
  }

  const SegmentationSetup& setup_;
  SegmentationSetup one_thread_;
  SegmentationSetup without_lift_off_;
  const std::vector<std::vector<PoseMatrix>>& poses_;
  const RefinementOptions& rigid_;
  const Eigen::Vector3d about_;
  std::vector<TiltCell>& cells_;
};

// With both tilts: rounds of searching each pair's grid again with the other
// held at its value.
constexpr int kMaxAlternations = 2;

// Rounds of refining the tilts and segmenting again at the refined ones. A
// round from a start degrees off can move the angles only part of the way
// (both-tilt seed 119 of scripts/tilt_search_accuracy.py, refined with the
// instruments: after 3 rounds the environment tilt still 2.2 deg off, the
// refinement from there at the tilts but the segmentation, made at the
// third round's angles, 38% right); the rounds stop as soon as the
// segmentation stops changing, so only such starts take more.
constexpr int kMaxPolishRounds = 6;

// The refinement with the tilts the search is for, from the angles reached.
RefinementOptions tilted_options(const RefinementOptions& refinement,
                                 const TiltSearchOptions& options,
                                 const std::array<double, 4>& angles) {
  RefinementOptions tilted = refinement;
  tilted.environment_tilt = options.environment;
  tilted.grasp_tilt = options.grasp;
  tilted.initial_tilt = angles;
  return tilted;
}

// Where a polish ended: the angles, the pivot, the segmentation there, and
// (judge) how the tilted refinement fares from there: which polish to take.
struct Polished {
  std::array<double, 4> angles{};
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  SegmentationOutcome outcome;
  int rounds = 0;
  bool fits = false;
  double misfit = std::numeric_limits<double>::infinity();
  double dof = 0.0;
  std::string why_not;  ///< when the judged refinement does not fit: why
};

// The grid's cell is only near the tilts, and with both tilts searched one
// after the other it can be far (the grasp's grid is scored with the
// environment upright): the tilted refinement from it, and the segmentation again
// at the angles it finds (by `segmentation`), until the segmentation stops changing.
Polished polish(const SegmentationSetup& segmentation,
                const std::vector<std::vector<PoseMatrix>>& poses,
                const RefinementOptions& refinement, const TiltSearchOptions& options,
                const std::array<double, 4>& angles, const Eigen::Vector3d& pivot) {
  Polished p;
  p.angles = angles;
  p.pivot = pivot;
  p.outcome = segment_and_estimate(segmentation, untilted_poses(poses, angles, pivot));
  for (int round = 1; round <= kMaxPolishRounds; ++round) {
    RefinementResult r;
    try {
      r = refine(segmentation.states, poses, p.outcome.estimate, p.outcome.noise,
                 tilted_options(refinement, options, p.angles));
    } catch (const std::invalid_argument&) {
      return p;
    }
    // A refinement that does not fit has not found the tilts: the start stays.
    if (!r.identifiable || !r.converged || !r.fits) return p;
    for (std::size_t k = 0; k < refinement::kTiltAngles; ++k)
      if (const auto it = r.parameters.find(refinement::kTiltNames[k]); it != r.parameters.end())
        p.angles[k] = it->second.value;
    if (options.environment)
      for (std::size_t a = 0; a < 3; ++a)
        if (const auto it = r.parameters.find(refinement.tilt_pivot[a]); it != r.parameters.end())
          p.pivot(static_cast<Eigen::Index>(a)) = it->second.value;
    SegmentationOutcome again =
        segment_and_estimate(segmentation, untilted_poses(poses, p.angles, p.pivot));
    const bool same = again.states == p.outcome.states;
    p.outcome = std::move(again);
    p.rounds = round;
    if (same) break;
  }
  return p;
}

// The tilted refinement from a polish's answer, segmented as configured: what
// the refinement proper will do from it.
void judge(const SegmentationSetup& setup, const std::vector<std::vector<PoseMatrix>>& poses,
           const RefinementOptions& refinement, const TiltSearchOptions& options, Polished& p) {
  try {
    const RefinementResult r = refine(setup.states, poses, p.outcome.estimate, p.outcome.noise,
                                      tilted_options(refinement, options, p.angles));
    p.fits = r.identifiable && r.converged && r.fits;
    p.misfit = r.dof > 0 ? r.chi2 / r.dof : std::numeric_limits<double>::infinity();
    p.dof = r.dof;
    if (!r.identifiable || !r.converged)
      p.why_not = r.reason;
    else if (!r.fits)
      p.why_not = "chi2/dof " + std::to_string(p.misfit) + " above the misfit limit";
  } catch (const std::invalid_argument& e) {
    p.fits = false;
    p.why_not = e.what();
  }
}

// A polish from which the tilted refinement fits beats one from which it does
// not, then the strictly smaller chi2/dof.
bool better(const Polished& a, const Polished& b) {
  if (a.fits != b.fits) return a.fits;
  return a.misfit < b.misfit;
}

// A fit at the noise level (noise_level.hpp); above it a search in the
// other order, or from other cells, is worth its time.
bool at_noise_level(const Polished& p) { return refinement::at_noise_level(p.misfit, p.dof); }

bool has_lift_off(const DecoderNetwork& network) {
  for (const bool may : network.may_lift_off)
    if (may) return true;
  return false;
}

// Where the pairs' grids, searched in one order, lead, and the polish from
// there. Without `found`, `note` says why.
struct Attempt {
  bool found = false;
  std::string note;
  int alternations = 0;
  bool without_lift_off = false;
  std::array<double, 4> start{};  ///< the cell the polish started from
  Polished polished;
};

// From the grids to a start: one order of the pairs' grids (0: grasp, 2:
// environment), the alternations, the pivot, the polish and its judgement.
class StartSearch {
 public:
  StartSearch(const SegmentationSetup& setup, const std::vector<std::vector<PoseMatrix>>& poses,
              const RefinementOptions& refinement, const TiltSearchOptions& options,
              const Eigen::Vector3d& about, PairSearch& search)
      : setup_(setup),
        poses_(poses),
        refinement_(refinement),
        options_(options),
        about_(about),
        search_(search),
        both_(options.environment && options.grasp) {}

  // Each pair's grid with the ones before it held at what they found.
  Attempt in_order(std::initializer_list<std::size_t> order) const {
    std::optional<Scored> best;
    std::array<double, 4> angles{};
    for (const std::size_t first : order) {
      if (!(first == 2 ? options_.environment : options_.grasp)) continue;
      best = search_.run(first, angles, options_);
      if (!best->cell.plausible) {
        Attempt out;
        out.note = std::string("no cell of the ") + (first == 2 ? "environment" : "grasp") +
                   " tilt's grid gives a rigid model that fits (best: " + best->cell.failure + ")";
        return out;
      }
      angles = best->cell.angles;
    }
    // The first pair's grid was scored with the other upright, so its cell
    // can absorb part of the other's tilt (measured: the grasp 4.8 deg off
    // and the environment right). Each pair's whole grid is searched again
    // with the other held at its value (coordinate descent), until neither
    // moves; a pair's new cell is taken only when it beats the best so far.
    int alternations = 0;
    if (both_) {
      for (int round = 0; round < kMaxAlternations; ++round) {
        const std::array<double, 4> before = best->cell.angles;
        for (const std::size_t first : {std::size_t{0}, std::size_t{2}}) {
          std::array<double, 4> held = best->cell.angles;
          held[first] = held[first + 1] = 0.0;
          std::optional<Scored> again = search_.run(first, held, options_);
          if (!again->cell.plausible || !better(again->cell, best->cell)) continue;
          best = std::move(again);
        }
        alternations = round + 1;
        if (best->cell.angles == before) break;
      }
    }
    Attempt out = from_cell(*best);
    out.alternations = alternations;
    return out;
  }

  // The polish from a plausible cell, judged.
  Attempt from_cell(const Scored& cell) const {
    Attempt out;
    out.start = cell.cell.angles;
    const std::array<double, 4>& angles = cell.cell.angles;
    // The pivot in W: the cell's point, seen untilted about `about`, turned
    // back. Untilting about it instead puts the poses in the tilted
    // environment's own axes, with the pivot where the refinement expects it.
    Eigen::Vector3d pivot = about_;
    if (options_.environment) {
      const auto seen = pivot_of(cell.outcome.estimate, refinement_.tilt_pivot);
      if (!seen) {
        out.note = "the cell's estimate has no value for the tilt pivot";
        return out;
      }
      pivot = about_ + refinement::tilt_rotation(angles[2], angles[3]) * (*seen - about_);
    }
    // The polish is run twice when the decoder has the lift-off: from a cell
    // degrees off, a segmentation with it carries the misfits through its
    // runs (both-tilt seed 124 of scripts/tilt_search_accuracy.py: no tilted
    // refinement fits from its cell), one without ends a run at each (seed
    // 119, with the changes where the likeliest sequence puts them: from a
    // cell 4 deg off, only the segmentation with it led the refinement to
    // the tilts). Each answer is segmented as configured and judged by the
    // tilted refinement from there, which is what the refinement proper will
    // run (a polish's own last refinement ran on its own segmentation, for
    // the one without the lift-off not the one reported); the one from which
    // it fits, with the smaller chi2/dof, is taken, the configured one on a
    // tie. Judged in any case: whether it fits decides whether more is tried
    // (below), and the note says so when it does not.
    out.polished = polish(setup_, poses_, refinement_, options_, angles, pivot);
    judge(setup_, poses_, refinement_, options_, out.polished);
    if (has_lift_off(setup_.network)) {
      std::optional<Polished> other;
      try {
        other = polish(search_.without_lift_off(), poses_, refinement_, options_, angles, pivot);
        other->outcome =
            segment_and_estimate(setup_, untilted_poses(poses_, other->angles, other->pivot));
        judge(setup_, poses_, refinement_, options_, *other);
      } catch (const Error&) {
        other.reset();  // only an alternative: the configured segmentation's polish stands
      }
      if (other && better(*other, out.polished)) {
        out.polished = std::move(*other);
        out.without_lift_off = true;
      }
    }
    out.found = true;
    return out;
  }

 private:
  const SegmentationSetup& setup_;
  const std::vector<std::vector<PoseMatrix>>& poses_;
  const RefinementOptions& refinement_;
  const TiltSearchOptions& options_;
  const Eigen::Vector3d about_;
  PairSearch& search_;
  const bool both_;
};

// A start good enough to stop at: the tilted refinement from it fits, at the
// noise level.
bool settled(const Attempt& a) { return a.found && a.polished.fits && at_noise_level(a.polished); }

// How many more plausible cells are polished when neither order's answer
// settles: each costs a polish (up to 7 segmentations and 6 refinements,
// twice with the lift-off) and its judgement.
constexpr std::size_t kMaxOtherCells = 3;

// The plausible cells no polish started from, the smallest rigid misfit first
// (the grid's best is the likeliest segmentation, which a cell degrees off
// can give: both-tilt seed 127 of scripts/tilt_search_accuracy.py).
std::vector<std::array<double, 4>> other_cells(const std::vector<TiltCell>& cells,
                                               const std::vector<std::array<double, 4>>& polished,
                                               std::size_t count) {
  std::vector<const TiltCell*> candidates;
  for (const TiltCell& c : cells) {
    if (!c.plausible || !std::isfinite(c.misfit)) continue;
    bool before = false;
    for (const auto& a : polished) before = before || same_angles(a, c.angles);
    if (!before) candidates.push_back(&c);
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const TiltCell* a, const TiltCell* b) { return a->misfit < b->misfit; });
  std::vector<std::array<double, 4>> out;
  for (std::size_t i = 0; i < candidates.size() && i < count; ++i)
    out.push_back(candidates[i]->angles);
  return out;
}

}  // namespace

std::vector<std::vector<PoseMatrix>> untilted_poses(
    const std::vector<std::vector<PoseMatrix>>& poses, const std::array<double, 4>& angles,
    const Eigen::Vector3d& pivot) {
  std::vector<std::vector<PoseMatrix>> out;
  out.reserve(poses.size());
  for (const auto& input : poses) {
    std::vector<PoseMatrix>& turned = out.emplace_back();
    turned.reserve(input.size());
    for (const PoseMatrix& pose : input)
      turned.push_back(refinement::tilted_pose(pose, angles, pivot));
  }
  return out;
}

TiltSearchResult search_tilt(const SegmentationSetup& setup,
                             const std::vector<std::vector<PoseMatrix>>& poses,
                             const RefinementOptions& refinement,
                             const TiltSearchOptions& options) {
  if (!(options.range > 0.0) || !std::isfinite(options.range) || !(options.step > 0.0) ||
      !std::isfinite(options.step) || options.halvings < 0)
    throw std::invalid_argument("tilt search: the range and the step must be positive");
  if (!options.environment && !options.grasp)
    throw std::invalid_argument("tilt search: neither the environment nor the grasp tilt");
  if (options.environment)
    for (const std::string& name : refinement.tilt_pivot)
      if (name.empty()) throw std::invalid_argument("tilt search: tilt_pivot is not set");
  RefinementOptions rigid = refinement;
  rigid.grasp_tilt = rigid.environment_tilt = false;
  // A cell is scored by how well the rigid model fits (chi2), which the
  // least-squares solution measures; the instruments correct a bias, not a fit.
  rigid.instruments = false;
  const Eigen::Vector3d about = mean_position(poses);

  TiltSearchResult result;
  PairSearch search(setup, poses, rigid, about, result.cells);
  const StartSearch starts(setup, poses, refinement, options, about, search);
  const bool both = options.environment && options.grasp;

  Attempt chosen = starts.in_order({0, 2});
  std::vector<std::array<double, 4>> polished_from;
  if (chosen.found) polished_from.push_back(chosen.start);
  // With both tilts, the environment's grid first when the grasp's first
  // found nothing, or nothing from which the tilted refinement fits: a large
  // hole tilt can leave no cell of the grasp's grid, the environment upright,
  // that fits (both-tilt seed 122 of scripts/tilt_search_accuracy.py: a hole
  // tilt of 2.85 deg, none of 185 cells plausible), while the environment's
  // grid, the grasp upright, finds one. The same when the refinement fits
  // but not at the noise level: the misfit limit lets through an answer
  // degrees off in the hole tilt (seed 119 with the tilts refined by least
  // squares: chi2/dof 2.58, a third of the samples segmented free). The one that fits, with the
  // smaller chi2/dof, is taken; the grasp's first on a tie.
  if (both && !settled(chosen)) {
    Attempt other = starts.in_order({2, 0});
    if (other.found) polished_from.push_back(other.start);
    if (other.found && (!chosen.found || better(other.polished, chosen.polished))) {
      chosen = std::move(other);
      result.environment_first = true;
    } else if (!other.found && !chosen.found) {
      chosen.note = "the grasp's grid first: " + chosen.note +
                    "; the environment's grid first: " + other.note;
    }
  }
  // Neither order's best cell led to a start that settles: the grids' best
  // is the likeliest segmentation among the plausible cells, and a cell
  // degrees off can be likelier than one near the tilts (seed 127: the best
  // cell's polish ended where no state's two-pass estimate is plausible, the
  // cell of the smallest rigid misfit, the grasp a degree off, led to the
  // tilts). So the plausible cells of the smallest misfit are polished too.
  if (both && chosen.found && !settled(chosen)) {
    for (const auto& angles : other_cells(result.cells, polished_from, kMaxOtherCells)) {
      const Scored cell = search.rescore(angles);
      if (!cell.cell.plausible) continue;
      Attempt other = starts.from_cell(cell);
      ++result.other_cells_polished;
      if (!other.found || !better(other.polished, chosen.polished)) continue;
      other.alternations = chosen.alternations;
      chosen = std::move(other);
      result.from_other_cell = true;
      if (settled(chosen)) break;
    }
  }
  if (!chosen.found) {
    result.note = chosen.note;
    return result;
  }
  result.alternations = chosen.alternations;
  result.polished_without_lift_off = chosen.without_lift_off;
  result.start_cell = chosen.start;
  Polished& polished = chosen.polished;
  result.refinement_fits = polished.fits;
  if (!polished.fits)
    result.note =
        "the tilted refinement does not fit from the start found (" + polished.why_not + ")";
  result.angles = polished.angles;
  result.pivot = polished.pivot;
  result.outcome = std::move(polished.outcome);
  result.polish_rounds = polished.rounds;
  result.found = true;
  return result;
}

}  // namespace contactid
