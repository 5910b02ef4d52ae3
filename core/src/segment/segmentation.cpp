#include "contactid/segment/segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "contactid/errors.hpp"
#include "contactid/parallel/parallel_for.hpp"
#include "contactid/segment/boundary_placement.hpp"
#include "contactid/segment/exact_scores.hpp"
#include "contactid/segment/onset_placement.hpp"
#include "contactid/solve/solve.hpp"
#include "contactid/task/sample_durations.hpp"

namespace contactid {
namespace {

// Exact synthetic data has no noise to measure; whitening by zero would
// divide by zero, so the estimate is floored at a level far below any sensor.
constexpr double kNoiseFloor = 1e-9;

DecoderNetwork network_of(const TaskConfig& task, std::size_t min_duration, double penalty) {
  DecoderNetwork net;
  for (const auto& s : task.states) net.states.push_back(s.name);
  // The paper's scores are acceptance votes, not likelihoods: its decision
  // stays the paper's, without the lift-off mixture.
  if (task.segmentation.method == SegmentationMethod::likelihood) {
    net.lift_off_cost = task.segmentation.lift_off_cost;
    for (const auto& s : task.states) net.may_lift_off.push_back(!s.contacts.empty());
  }
  const std::size_t S = net.states.size();
  auto index = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(net.states.begin(), net.states.end(), name) -
                                    net.states.begin());
  };
  net.allowed.assign(S, std::vector<unsigned char>(S, 0));
  for (const auto& [from, tos] : task.transitions)
    for (const auto& to : tos)
      if (index(from) < S && index(to) < S) net.allowed[index(from)][index(to)] = 1;
  net.initial = std::min(index(task.initial_state), S - 1);
  net.min_duration = min_duration;
  net.switch_cost = penalty;
  // initial_state is "the state every trial starts in": a hard constraint.
  net.initial_cost = std::numeric_limits<double>::infinity();
  return net;
}

std::vector<Segment> runs(std::size_t input, const std::vector<PoseMatrix>& poses,
                          const std::vector<std::string>& states) {
  std::vector<Segment> out;
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (out.empty() || out.back().state != states[i]) {
      out.push_back(Segment{input, states[i], i, i, poses[i].t, poses[i].t});
    } else {
      out.back().last = i;
      out.back().t_end = poses[i].t;
    }
  }
  return out;
}

// The global parameters each state's scoring holds fixed: the state's own
// final solution where it has one (pass 2 made its values consistent with
// each other: c1 alone separates h from L poorly, so its L only fits its
// data together with the h it was solved with), otherwise the best estimate.
// A state scored by its exact conditions reads the best estimates of what
// they read (it has no solution of its own).
std::vector<FixedValues> known_globals(const SegmentationSetup& setup,
                                       const EstimationResult& estimate,
                                       const std::vector<unsigned char>& by_exact) {
  std::vector<FixedValues> fixed(setup.states.size());
  for (std::size_t s = 0; s < setup.states.size(); ++s) {
    const StateModel& state = setup.states[s];
    if (by_exact[s]) {
      fixed[s] = exact_parameter_values(state, estimate);
      continue;
    }
    const StateEstimate* own = nullptr;
    for (const auto& e : estimate.states)
      if (e.state == state.name && e.solution.identifiable) own = &e;
    const auto globals = state.global_parameters();
    for (const auto& name : globals) {
      const int j = own ? own->solution.index_of(name) : -1;
      if (j >= 0) {
        fixed[s].values[name] = own->solution.x(j);
        for (const auto& other : globals) {
          const int k = own->solution.index_of(other);
          if (k >= 0) fixed[s].covariance[name][other] = own->solution.covariance(j, k);
        }
        continue;
      }
      const auto it = estimate.parameters.find(name);
      if (it != estimate.parameters.end() && std::isfinite(it->second.value)) {
        fixed[s].values[name] = it->second.value;
        fixed[s].covariance[name][name] = it->second.std * it->second.std;
      }
    }
  }
  return fixed;
}

// At most this many hypotheses per state (windows spread evenly over the inputs).
constexpr std::size_t kMaxHypotheses = 40;
// The loop's rounds keep what the scores read from the poses alone
// (pose_rows_for_scoring) from round to round while it takes at most this
// much: each round otherwise asks the plugins for 7 rows per contact and
// sample again (14% of a tilt search cell's time, perf 2026-12-25). At
// 6.9 KB per sample over the example's states (pose_rows_bytes' estimate),
// 50 Hz logs of up to ~13 minutes keep theirs; 1 kHz logs of more than
// ~40 s are scored as before (10 minutes would take gigabytes).
constexpr std::size_t kRoundRowsBudget = std::size_t{256} << 20;
// Windows per stretch of the proposals' support (support_stretches).
constexpr std::size_t kSupportPieceWindows = 20;

// The start of the loop. Windows of 30 samples do not tell the states apart
// while the global parameters are free (each model fits most short motions;
// DESIGN.md section 4), but the global parameters are shared by the whole
// log: the right ones explain every sample of their state, wrong ones a few.
// So each window of each state proposes its global parameters (a free fit),
// and the proposal that explains the most evidence over all inputs (sum of
// the positive sample scores with it fixed) is the state's start.
// The stretches of the inputs the proposals' support is summed over: every
// input whole while the log holds at most `budget_windows` windows of
// samples (0: no limit), otherwise that many windows' worth in stretches of
// kSupportPieceWindows windows (at the default window about one insertion
// of the simulator's) spread evenly over each input, the inputs taking
// their share by length. Each stretch is scored like an input of its own.
std::vector<std::span<const PoseMatrix>> support_stretches(
    const std::vector<std::vector<PoseMatrix>>& poses, std::size_t window,
    std::size_t budget_windows) {
  std::size_t total = 0;
  for (const auto& p : poses) total += p.size();
  std::vector<std::span<const PoseMatrix>> out;
  const std::size_t budget = budget_windows * std::max<std::size_t>(window, 1);
  const std::size_t piece =
      std::min(kSupportPieceWindows * std::max<std::size_t>(window, 1), budget);
  if (budget_windows == 0 || total <= budget || piece == 0) {
    for (const auto& p : poses) out.emplace_back(p);
    return out;
  }
  const double pieces = static_cast<double>(budget / piece);
  for (const auto& p : poses) {
    const std::size_t n = p.size();
    const auto share = static_cast<std::size_t>(
        std::llround(pieces * static_cast<double>(n) / static_cast<double>(total)));
    const std::size_t count = std::max<std::size_t>(share, 1);
    if (count * piece >= n) {
      out.emplace_back(p);
      continue;
    }
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t first = count == 1 ? (n - piece) / 2 : j * (n - piece) / (count - 1);
      out.emplace_back(p.data() + first, piece);
    }
  }
  return out;
}

// What the loop's rounds keep per input and state (index input * states +
// state): the unweighted window fits, from round to round (the globals'
// values change, not which are fixed), and the rows while they fit the
// budget. The scores are the same to the bit with or without.
struct RoundRows {
  std::vector<ReferenceFits> reference;
  std::vector<PoseRowsForScoring> rows;
  std::vector<unsigned char> built;
  bool keep = false;
};

// A stretch that is a whole input scores the very poses the rounds score:
// its rows and fits go to `rounds` (where it keeps rows) instead of being
// built again there.
std::vector<FixedValues> initial_globals(const SegmentationSetup& setup,
                                         const std::vector<std::vector<PoseMatrix>>& poses,
                                         const PoseNoise& noise, std::size_t& support_samples,
                                         RoundRows& rounds) {
  std::vector<FixedValues> fixed(setup.states.size());
  std::size_t total = 0;
  for (const auto& p : poses) total += p.size();
  const std::size_t W = setup.scores.window;
  // Every state's proposals first (cheap: one window each), then their
  // support over the whole log, the costly part, in parallel: each proposal
  // is scored on its own, and the choice below goes through them in order.
  struct Proposal {
    std::size_t state;
    FixedValues values;
    double support = 0.0;
  };
  std::vector<Proposal> proposals;
  for (std::size_t s = 0; s < setup.states.size(); ++s) {
    const StateModel& state = setup.states[s];
    const auto globals = state.global_parameters();
    if (state.contacts.empty() || globals.empty()) continue;
    const std::size_t stride =
        std::max<std::size_t>({W / 2, 1, total / std::max<std::size_t>(kMaxHypotheses, 1)});
    for (std::size_t k = 0; k < poses.size(); ++k) {
      for (std::size_t first = 0; first + W <= poses[k].size(); first += stride) {
        const SegmentPoses part{std::span<const PoseMatrix>(poses[k].data() + first, W), 0};
        SolveOptions options;  // LS: a proposal, not an estimate
        options.max_std = std::numeric_limits<double>::infinity();
        options.max_regressor_noise_share = std::numeric_limits<double>::infinity();
        const Solution sol = solve_system(
            build_state_system(state, std::span<const SegmentPoses>(&part, 1)), options);
        if (!sol.identifiable) continue;
        FixedValues proposal;
        bool ok = true;
        for (std::size_t g = 0; g < globals.size() && ok; ++g) {
          const double v = sol.x(static_cast<Eigen::Index>(g));
          ok = within_bounds(setup.estimation, globals[g], v);
          proposal.values[globals[g]] = v;
        }
        if (ok) proposals.push_back(Proposal{s, std::move(proposal)});
      }
    }
  }
  const auto stretches = support_stretches(poses, W, setup.proposal_support_windows);
  support_samples = 0;
  for (const auto& stretch : stretches) support_samples += stretch.size();
  // What the scores read from the poses alone is the same for every proposal
  // of a state: built once per state and stretch, one state at a time (at
  // 1 kHz that is ~200 MB for c23 over the 120,000 samples of support).
  for (std::size_t s = 0; s < setup.states.size(); ++s) {
    std::vector<std::size_t> of_state;
    for (std::size_t j = 0; j < proposals.size(); ++j)
      if (proposals[j].state == s) of_state.push_back(j);
    if (of_state.empty()) continue;
    const StateModel& state = setup.states[s];
    ScoreSettings scores_only = setup.scores;
    scores_only.window_diagnostics = false;
    // So are the unweighted window fits: every proposal fixes the state's
    // globals, only to other values. Built before the proposals share them
    // (likelihood_scores only reads a reference that holds its fits).
    FixedValues globals_fixed;
    for (const std::string& g : state.global_parameters()) globals_fixed.values[g] = 0.0;
    std::vector<PoseRowsForScoring> rows(stretches.size());
    std::vector<ReferenceFits> reference(stretches.size());
    parallel_for(stretches.size(), setup.estimation.threads, [&](std::size_t t) {
      rows[t] = pose_rows_for_scoring(state, stretches[t]);
      reference[t] = reference_fits(rows[t].rows, globals_fixed, scores_only);
    });
    parallel_for(of_state.size(), setup.estimation.threads, [&](std::size_t q) {
      Proposal& p = proposals[of_state[q]];
      for (std::size_t t = 0; t < stretches.size(); ++t)
        for (double v : likelihood_scores(state, stretches[t], p.values, noise, scores_only,
                                          &rows[t], &reference[t])
                            .score)
          p.support += std::max(v, 0.0);
    });
    for (std::size_t t = 0; t < stretches.size() && rounds.keep; ++t)
      for (std::size_t k = 0; k < poses.size(); ++k)
        if (stretches[t].data() == poses[k].data() && stretches[t].size() == poses[k].size()) {
          const std::size_t j = k * setup.states.size() + s;
          rounds.rows[j] = std::move(rows[t]);
          rounds.built[j] = 1;
          rounds.reference[j] = std::move(reference[t]);
        }
  }
  std::vector<double> best(setup.states.size(), 0.0);
  for (auto& p : proposals)
    if (p.support > best[p.state]) {
      best[p.state] = p.support;
      fixed[p.state] = std::move(p.values);
    }
  return fixed;
}

PoseNoise noise_for(const SegmentationSetup& setup,
                    const std::vector<std::vector<PoseMatrix>>& poses, bool& estimated) {
  estimated = !setup.noise.has_value();
  if (setup.noise) return *setup.noise;
  PoseNoise noise = estimate_pose_noise(poses, setup.estimation.threads);
  if (noise.samples == 0)
    throw NotIdentifiable(
        "the pose noise cannot be estimated from inputs this short (each needs at least 9 "
        "samples); give it in the task config under noise: {position_std, orientation_std}");
  noise.position_std = std::max(noise.position_std, kNoiseFloor);
  noise.orientation_std = std::max(noise.orientation_std, kNoiseFloor);
  return noise;
}

}  // namespace

SegmentationSetup segmentation_setup(const TaskConfig& task, std::vector<StateModel> states,
                                     EstimationOptions estimation) {
  const SegmentationSettings& s = task.segmentation;
  SegmentationSetup setup;
  setup.states = std::move(states);
  setup.network = network_of(task, s.min_segment_samples, s.switch_penalty);
  setup.scores.window = s.window;
  setup.scores.window_stride = window_stride_of(s);
  setup.scores.alignment = s.alignment;
  setup.scores.outlier_scale = s.outlier_scale;
  setup.scores.residual_cap = s.residual_cap;
  setup.scores.r2_threshold = s.r2_threshold;
  setup.scores.condition_limit = s.condition_limit;
  setup.scores.estimator = s.estimator;
  setup.method = s.method;
  setup.boundaries = s.boundaries;
  setup.max_iterations = s.max_iterations;
  setup.proposal_support_windows = s.proposal_support_windows;
  setup.onsets.reach_seconds = s.onset_reach_seconds;
  if (task.noise) setup.noise = PoseNoise{task.noise->position_std, task.noise->orientation_std, 0};
  setup.estimation = std::move(estimation);
  return setup;
}

SegmentationOutcome segment_and_estimate(const SegmentationSetup& setup,
                                         const std::vector<std::vector<PoseMatrix>>& poses) {
  SegmentationOutcome out;
  const bool paper = setup.method == SegmentationMethod::paper;
  out.boundaries = paper ? BoundaryRule::most_likely : setup.boundaries;
  if (!paper) out.noise = noise_for(setup, poses, out.noise_estimated);
  const std::size_t S = setup.states.size();
  EstimationOptions inner = setup.estimation;
  inner.window = 0;  // per-window estimates only for the final report

  // States scored by their exact conditions; the paper's acceptance test has
  // no place for them: they stay rejected.
  std::vector<unsigned char> by_exact(S, 0);
  if (!paper)
    for (std::size_t s = 0; s < S; ++s) by_exact[s] = setup.states[s].only_exact_conditions();
  RoundRows kept;
  kept.reference.resize(poses.size() * S);
  kept.rows.resize(poses.size() * S);
  kept.built.assign(poses.size() * S, 0);
  std::size_t rows_bytes = 0;
  for (std::size_t k = 0; k < poses.size() && !paper; ++k)
    for (std::size_t s = 0; s < S; ++s)
      if (!setup.states[s].contacts.empty() && !by_exact[s])
        rows_bytes += pose_rows_bytes(setup.states[s], poses[k].size());
  kept.keep = !paper && rows_bytes <= kRoundRowsBudget;

  // The rounds' scores are handed to the threads the costliest first, so
  // that the last to finish is a small one: with one input they are four
  // pieces, c23's twice c1's (at 1 kHz 1.1-1.2 s against 0.3-0.4 s), and in
  // index order two threads waited for c23 alone. The cost grows with a
  // sample's rows and unknowns, as pose_rows_bytes does.
  std::vector<std::size_t> costliest_first(poses.size() * S), cost(poses.size() * S, 0);
  std::iota(costliest_first.begin(), costliest_first.end(), std::size_t{0});
  for (std::size_t j = 0; j < cost.size(); ++j)
    if (!setup.states[j % S].contacts.empty())
      cost[j] = pose_rows_bytes(setup.states[j % S], poses[j / S].size());
  std::stable_sort(costliest_first.begin(), costliest_first.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });

  std::vector<FixedValues> fixed(S);
  if (!paper) fixed = initial_globals(setup, poses, out.noise, out.proposal_support_samples, kept);
  std::vector<std::vector<std::vector<std::string>>> history;  // every round's labels
  std::vector<Eigen::MatrixXd> chosen_scores;                  // of out.chosen_iteration
  std::vector<std::vector<std::size_t>> chosen_paths;          // its decoded state indices
  double best_likelihood = -std::numeric_limits<double>::infinity();
  EstimationResult last_estimate;  // the loop's latest, for the onsets
  const std::size_t rounds = paper ? 1 : std::max<std::size_t>(setup.max_iterations, 1);
  for (std::size_t round = 0; round < rounds; ++round) {
    std::vector<std::vector<std::string>> labels(poses.size());
    std::vector<std::map<std::string, WindowDiagnostics>> windows(poses.size());
    std::vector<Eigen::MatrixXd> round_scores(poses.size());
    std::vector<std::vector<std::size_t>> round_paths(poses.size());
    SegmentationIteration it;
    // Every input's and state's scores are independent of the others'.
    std::vector<StateScores> scored(poses.size() * S);
    parallel_for(scored.size(), setup.estimation.threads, [&](std::size_t q) {
      const std::size_t j = costliest_first[q], k = j / S, s = j % S;
      const StateModel& state = setup.states[s];
      if (state.contacts.empty()) return;  // free: the reference, score 0
      if (paper) {
        scored[j] = paper_scores(state, poses[k], setup.scores);
      } else if (by_exact[s]) {
        scored[j] = exact_condition_scores(state, poses[k], fixed[s], out.noise, setup.scores);
      } else {
        if (kept.keep && !kept.built[j]) {  // each j is one thread's
          kept.rows[j] = pose_rows_for_scoring(state, poses[k]);
          kept.built[j] = 1;
        }
        scored[j] = likelihood_scores(state, poses[k], fixed[s], out.noise, setup.scores,
                                      kept.keep ? &kept.rows[j] : nullptr, &kept.reference[j]);
      }
    });
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const auto n = static_cast<Eigen::Index>(poses[k].size());
      Eigen::MatrixXd scores = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(S));
      for (std::size_t s = 0; s < S; ++s) {
        const StateModel& state = setup.states[s];
        if (state.contacts.empty()) continue;
        StateScores& sc = scored[k * S + s];
        scores.col(static_cast<Eigen::Index>(s)) =
            Eigen::Map<const Eigen::VectorXd>(sc.score.data(), n);
        windows[k][state.name] = std::move(sc.windows);
      }
      const std::vector<std::size_t>& path = round_paths[k] = decode_states(scores, setup.network);
      round_scores[k] = std::move(scores);
      // The path's own scores, a lifted-off sample at its full misfit: the
      // lift-off decides where runs start and end, but a segmentation (or a
      // tilt, tilt_search.cpp) is not made likelier by the samples it does
      // not explain.
      for (std::size_t i = 0; i < path.size(); ++i) {
        labels[k].push_back(setup.network.states[path[i]]);
        it.log_likelihood +=
            round_scores[k](static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(path[i]));
        if (i > 0 && path[i] != path[i - 1]) it.log_likelihood -= setup.network.switch_cost;
      }
    }
    for (std::size_t s = 0; s < S; ++s)
      if (!fixed[s].values.empty()) it.fixed[setup.states[s].name] = fixed[s].values;
    for (std::size_t k = 0; k < labels.size(); ++k)
      for (std::size_t i = 0; i < labels[k].size(); ++i)
        it.changed_samples += history.empty() || history.back()[k][i] != labels[k][i];
    out.iterations.push_back(it);
    // The first round's scores rest on proposals, not estimates: any later
    // round is preferred to it.
    const bool fixed_point = round > 0 && it.changed_samples == 0;
    if (round <= 1 || fixed_point || it.log_likelihood > best_likelihood) {
      best_likelihood = it.log_likelihood;
      out.chosen_iteration = round;
      out.states = labels;
      out.windows = std::move(windows);
      chosen_scores = std::move(round_scores);
      chosen_paths = std::move(round_paths);
    }
    if (fixed_point) {
      out.converged = true;
      break;
    }
    // Back to a segmentation of two or more rounds ago: the loop cycles and
    // the likeliest segmentation seen is kept.
    if (std::find(history.begin(), history.end(), labels) != history.end()) {
      out.cycled = true;
      break;
    }
    if (paper || round + 1 == rounds) break;
    std::vector<Segment> segments;
    for (std::size_t k = 0; k < labels.size(); ++k) {
      auto r = runs(k, poses[k], labels[k]);
      segments.insert(segments.end(), r.begin(), r.end());
    }
    last_estimate = estimate_segments(setup.states, poses, segments, inner);
    fixed = known_globals(setup, last_estimate, by_exact);
    history.push_back(std::move(labels));
  }
  out.converged = out.converged || paper;
  out.posterior_states = setup.network.states;
  for (std::size_t k = 0; k < chosen_scores.size(); ++k) {
    out.posteriors.push_back(state_posteriors(chosen_scores[k], setup.network,
                                              kPosteriorStoredValues, setup.estimation.threads));
    // The loop itself runs on the likeliest sequences: moving the changes in
    // every round let the loop cycle where it had settled (1% clearance, seed
    // 116 of scripts/automatic_accuracy.py), so only the answer's move.
    if (out.boundaries == BoundaryRule::posterior_median)
      for (std::size_t i = 0;
           const std::size_t s : posterior_median_boundaries(chosen_paths[k], chosen_scores[k],
                                                             out.posteriors[k], setup.network))
        out.states[k][i++] = setup.network.states[s];
  }
  if (!paper && setup.onsets.reach_seconds > 0.0 && !last_estimate.parameters.empty())
    for (std::size_t k = 0; k < out.states.size(); ++k) {
      std::size_t moved = 0;
      out.states[k] = place_onsets(out.states[k], poses[k], setup.states, setup.network,
                                   last_estimate, out.noise, setup.scores, setup.onsets, &moved);
      out.onsets_moved += moved;
    }
  for (std::size_t k = 0; k < out.states.size(); ++k) {
    auto r = runs(k, poses[k], out.states[k]);
    out.segments.insert(out.segments.end(), r.begin(), r.end());
  }
  out.estimate = estimate_segments(setup.states, poses, out.segments, setup.estimation);
  return out;
}

}  // namespace contactid
