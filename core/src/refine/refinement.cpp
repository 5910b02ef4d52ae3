#include "contactid/refine/refinement.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "../estimate/derived_rows.hpp"
#include "crlb.hpp"
#include "exact_cost.hpp"
#include "instrumented_solve.hpp"
#include "refine_problem.hpp"
#include "whitened_residual.hpp"

namespace contactid {
namespace {

using refinement::Problem;
using refinement::SampleRows;
using refinement::YEntry;

// Ceres' autodiff evaluates y from the sample's blocks (in the order it was
// given them) and the whitened residual from y.
class SampleCost {
 public:
  SampleCost(const SampleRows& rows, std::vector<std::size_t> blocks)
      : rows_(rows), blocks_(std::move(blocks)) {}

  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    using std::cos;
    using std::sin;
    std::vector<T> y(rows_.y.size());
    for (std::size_t j = 0; j < rows_.y.size(); ++j) {
      const YEntry& e = rows_.y[j];
      const T& v = p[local(e.block)][0];
      switch (e.kind) {
        case YEntry::Kind::direct:
          y[j] = v;
          break;
        case YEntry::Kind::rim_x:
          y[j] = p[local(e.centre)][0] + p[local(e.radius)][0] * cos(v);
          break;
        case YEntry::Kind::rim_y:
          y[j] = p[local(e.centre)][0] + p[local(e.radius)][0] * sin(v);
          break;
      }
    }
    T tilt[refinement::kTiltAngles];
    for (std::size_t k = 0; k < rows_.tilts.size(); ++k)
      tilt[k] = p[local(rows_.tilts[k].block)][0];
    refinement::whitened_residual(rows_, y.data(), tilt, residual);
    return true;
  }

 private:
  std::size_t local(std::size_t block) const {
    return static_cast<std::size_t>(std::find(blocks_.begin(), blocks_.end(), block) -
                                    blocks_.begin());
  }
  const SampleRows& rows_;
  std::vector<std::size_t> blocks_;
};

std::vector<std::size_t> blocks_of(const SampleRows& s) {
  std::vector<std::size_t> out;
  auto add = [&](std::size_t b) {
    if (std::find(out.begin(), out.end(), b) == out.end()) out.push_back(b);
  };
  for (const YEntry& e : s.y) {
    add(e.block);
    if (e.kind != YEntry::Kind::direct) {
      add(e.centre);
      add(e.radius);
    }
  }
  for (const refinement::TiltColumn& c : s.tilts) add(c.block);
  return out;
}

double chi_square(const Problem& problem, const std::vector<double>& values) {
  double sum = 0.0;
  for (const SampleRows& s : problem.samples) {
    const Eigen::VectorXd y = refinement::assemble_y(s.y, values);
    Eigen::VectorXd r(s.A.rows());
    double tilt[refinement::kTiltAngles];
    for (std::size_t k = 0; k < s.tilts.size(); ++k) tilt[k] = values[s.tilts[k].block];
    refinement::whitened_residual(s, y.data(), tilt, r.data());
    sum += r.squaredNorm();
  }
  for (const refinement::ExactSample& e : problem.exact) {
    Eigen::VectorXd r(e.residuals);
    if (refinement::whitened_exact(e, problem.tilt,
                                   refinement::exact_block_values(e, values).data(), r.data()))
      sum += r.squaredNorm();
  }
  return sum;
}

// Rounds of solving with the exact samples' weights refreshed at the last
// solution: their covariance moves with the estimate (orientation noise),
// held during a solve so that the Jacobian is of the residuals alone.
constexpr int kMaxWeightRounds = 4;

// Below this largest change of a global between rounds, relative to
// (1 + |value|), the weights have settled (for the peg, ~1e-6 of a
// Cramér-Rao std of 2e-5 m).
constexpr double kWeightsSettled = 1e-11;

// Refreshes every exact sample's weights at `values` (a sample whose
// refresh fails keeps its last ones).
void refresh_weights(Problem& problem, const std::vector<double>& values) {
  for (refinement::ExactSample& e : problem.exact)
    refinement::refresh_exact_weights(e, problem.tilt,
                                      refinement::exact_block_values(e, values).data());
}

// Retires the exact samples whose condition is undefined at `values` at
// their measured pose (refine_problem.hpp): the next solve would fail at its
// first evaluation. Returns how many samples went.
std::size_t retire_undefined(Problem& problem, const std::vector<double>& values) {
  std::size_t samples = 0;
  for (refinement::ExactSample& e : problem.exact) {
    if (e.retired || refinement::exact_defined(e, problem.tilt,
                                               refinement::exact_block_values(e, values).data()))
      continue;
    e.retired = true;
    ++samples;
  }
  return samples;
}

// ceres::Covariance of the global blocks; empty when it cannot be computed.
Eigen::MatrixXd ceres_covariance(ceres::Problem& cp, std::vector<double>& values,
                                 const std::vector<std::size_t>& globals) {
  ceres::Covariance::Options options;
  // QR of the Jacobian itself, not an SVD of J^T J: the blocks mix units
  // (angles, metres), so the unscaled J^T J of a well-posed problem can have
  // a reciprocal condition number near 1e-14, which DENSE_SVD calls rank
  // deficient. Identifiability is judged on the scaled information instead
  // (fisher_information), before this is called.
  options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t a : globals)
    for (std::size_t b : globals)
      if (a <= b) pairs.emplace_back(&values[a], &values[b]);
  if (!covariance.Compute(pairs, &cp)) return {};
  const auto n = static_cast<Eigen::Index>(globals.size());
  Eigen::MatrixXd C(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i; j < n; ++j) {
      double c = 0.0;
      covariance.GetCovarianceBlock(&values[globals[static_cast<std::size_t>(i)]],
                                    &values[globals[static_cast<std::size_t>(j)]], &c);
      C(i, j) = C(j, i) = c;
    }
  return C;
}

// The contacts' derived quantities (ContactModel::derive, e.g. the radius
// hypot(u, v) of a fixed-point contact) from the refined values: per segment,
// with gradients carried through to the blocks, then one generalised mean per
// name. Their covariance is the Cramér-Rao one (the Ceres covariance of the
// globals equals it to ~1%, RefineExact/RefineNoise), scaled like the rest.
void add_derived(const Problem& problem, const std::vector<double>& values,
                 const Eigen::MatrixXd& crlb, const EstimationResult& start,
                 const RefinementOptions& options, RefinementResult& result) {
  const auto nb = static_cast<Eigen::Index>(problem.blocks.size());
  std::map<std::string, std::vector<DerivedRow>> by_name;
  for (const refinement::SegmentMap& seg : problem.segments) {
    const StateModel& state = *seg.state;
    Solution sol;
    sol.x = refinement::assemble_y(seg.y, values);
    const StateLayout layout = state_layout(state, 1);
    const auto partials = refinement::y_partials(seg.y, values);
    for (std::size_t c = 0; c < state.contacts.size(); ++c)
      for (DerivedRow& row : derived_rows(state, layout, sol, 0, c)) {
        Eigen::RowVectorXd over_blocks = Eigen::RowVectorXd::Zero(nb);
        for (const refinement::YPartial& p : partials)
          over_blocks(static_cast<Eigen::Index>(p.block)) += row.gradient(p.entry) * p.value;
        row.gradient = std::move(over_blocks);
        by_name[row.name].push_back(std::move(row));
      }
  }
  for (const auto& [name, rows] : by_name) {
    if (result.parameters.count(name)) continue;  // a global of another contact
    const ParameterEstimate bound = combine(rows, crlb, "refinement");
    RefinedParameter p;
    p.value = bound.value;
    p.crlb_std = bound.std;
    p.std = result.std_scale * bound.std;
    const auto before = start.parameters.find(name);
    p.start = before != start.parameters.end() ? before->second.value
                                               : std::numeric_limits<double>::quiet_NaN();
    const auto limits = options.bounds.find(name);
    if (!std::isfinite(p.value) ||
        (limits != options.bounds.end() &&
         (p.value < limits->second.first || p.value > limits->second.second))) {
      result.notes.push_back("derived " + name + " = " + std::to_string(p.value) +
                             " is outside its bounds: not reported");
      continue;
    }
    if (!(p.crlb_std <= options.max_std)) {
      result.notes.push_back(name + " not identifiable: Cramér-Rao std " +
                             std::to_string(p.crlb_std) + " m");
      continue;
    }
    result.parameters[name] = p;
  }
}

std::string not_identifiable(const refinement::Information& info,
                             const RefinementOptions& options) {
  std::ostringstream out;
  out << "not identifiable: condition number " << std::setprecision(3) << info.condition_number
      << " (limit " << options.condition_limit << "), weakest direction " << info.weakest_direction;
  return out.str();
}

RefinementResult refine_at(const std::vector<StateModel>& states,
                           const std::vector<std::vector<PoseMatrix>>& poses,
                           const EstimationResult& start, const PoseCovarianceAt& noise,
                           const RefinementOptions& options, const refinement::TiltModel& tilt,
                           std::map<std::string, double>* solved = nullptr);

// A circle whose centre or radius the refinement knows only to more than
// this share of the radius is not pinned by the points. Through one heading
// the points can pass the condition limit just (condition number 5e3-8e3)
// and the centre's coordinate along the rim's tangent then comes out with a
// std of about the radius itself, where the two-pass circle fit, from the
// peg's lean towards the centre, gave micrometres (4 of 500 seeds of the
// single insertion, scripts/automatic_accuracy.py). Pinned circles are far
// from it: a std of at most 1% of the radius through three headings at
// 0.1 mm, 2e-6 of it through one heading on exact poses.
constexpr double kCircleStdOverRadius = 0.1;

// Why the refined circle is not pinned; empty when it is.
std::string circle_not_pinned(const RefinementResult& result, const EstimationResult& start,
                              const RefinementOptions& options) {
  const auto radius = start.parameters.find(options.circle_radius);
  if (radius == start.parameters.end() || !(radius->second.value > 0.0)) return {};
  for (const std::string* name :
       {&options.circle_center_x, &options.circle_center_y, &options.circle_radius}) {
    const auto refined = result.parameters.find(*name);
    const double std = refined == result.parameters.end() ? std::numeric_limits<double>::infinity()
                                                          : refined->second.std;
    if (std <= kCircleStdOverRadius * radius->second.value) continue;
    std::ostringstream out;
    out << std::setprecision(3) << "not pinned: " << *name << " std " << std << " m, more than "
        << kCircleStdOverRadius << " of the radius";
    return out.str();
  }
  return {};
}

// When the points do not pin a circle (one insertion from one heading: two
// clusters), the rest can still be refined with the points free; the circle's
// parameters then keep their two-pass values, and the notes say why.
RefinementResult without_circle(const std::vector<StateModel>& states,
                                const std::vector<std::vector<PoseMatrix>>& poses,
                                const EstimationResult& start, const PoseCovarianceAt& noise,
                                RefinementOptions options, const refinement::TiltModel& tilt,
                                const std::string& why) {
  options.circle_center_x.clear();
  options.circle_center_y.clear();
  options.circle_radius.clear();
  RefinementResult result = refine_at(states, poses, start, noise, options, tilt);
  std::erase_if(result.notes, [](const std::string& n) { return n.rfind("no circle", 0) == 0; });
  result.notes.insert(result.notes.begin(),
                      "with the " + options.point_label + " points on one circle, " + why +
                          "; refined with the points free, the circle's parameters not refined");
  return result;
}

}  // namespace

RefinementResult refine(const std::vector<StateModel>& states,
                        const std::vector<std::vector<PoseMatrix>>& poses,
                        const EstimationResult& start, const PoseNoise& noise,
                        const RefinementOptions& options) {
  if (!(noise.position_std > 0.0) && !(noise.orientation_std > 0.0))
    throw std::invalid_argument(
        "refine: the pose noise model is zero; the residuals cannot be weighted");
  Eigen::Matrix<double, 6, 1> variances;
  variances.head<3>().setConstant(noise.position_std * noise.position_std);
  variances.tail<3>().setConstant(noise.orientation_std * noise.orientation_std);
  const Eigen::Matrix<double, 6, 6> covariance = variances.asDiagonal();
  return refine(
      states, poses, start, [&covariance](std::size_t, std::size_t) { return covariance; },
      options);
}

namespace {

RefinementResult refine_at(const std::vector<StateModel>& states,
                           const std::vector<std::vector<PoseMatrix>>& poses,
                           const EstimationResult& start, const PoseCovarianceAt& noise,
                           const RefinementOptions& options, const refinement::TiltModel& tilt,
                           std::map<std::string, double>* solved) {
  RefinementResult result;
  Problem problem = refinement::build_problem(states, poses, start, noise, options, tilt);
  result.notes = problem.notes;
  result.states = problem.states;
  result.exact_states = problem.exact_states;
  if (problem.samples.empty() && problem.exact.empty()) {
    result.reason = "nothing to refine";
    return result;
  }
  std::vector<double> values;
  for (const auto& b : problem.blocks) values.push_back(b.value);

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem cp(problem_options);
  // Huber at huber_scale noise stds on a sample's whitened residual norm.
  const auto loss_for = [&options](Eigen::Index rows) -> ceres::LossFunction* {
    if (!(options.huber_scale > 0.0)) return nullptr;
    return new ceres::HuberLoss(refinement::huber_threshold(options.huber_scale, rows));
  };
  for (const SampleRows& s : problem.samples) {
    std::vector<std::size_t> blocks = blocks_of(s);
    auto* cost = new ceres::DynamicAutoDiffCostFunction<SampleCost, 4>(new SampleCost(s, blocks));
    std::vector<double*> pointers;
    for (std::size_t b : blocks) {
      cost->AddParameterBlock(1);
      pointers.push_back(&values[b]);
    }
    cost->SetNumResiduals(static_cast<int>(s.A.rows()));
    cp.AddResidualBlock(cost, loss_for(s.A.rows()), pointers);
    result.residuals += static_cast<std::size_t>(s.A.rows());
  }
  for (const refinement::ExactSample& e : problem.exact) {
    std::vector<double*> pointers;
    for (std::size_t b : e.blocks) pointers.push_back(&values[b]);
    cp.AddResidualBlock(new refinement::ExactCost(e, problem.tilt), loss_for(e.residuals),
                        pointers);
    result.residuals += static_cast<std::size_t>(e.residuals);
  }
  result.samples = problem.samples.size() + problem.exact.size();
  result.boundary_samples_left_out = problem.boundary_samples_left_out;
  result.unknowns = problem.blocks.size();

  // A direction the data does not excite would let the solver wander along
  // it until the iteration limit: say so from the start instead.
  if (const refinement::Information at_start =
          refinement::fisher_information(problem, values, options.condition_limit, options.threads);
      at_start.covariance.size() == 0) {
    if (problem.circle)
      return without_circle(states, poses, start, noise, options, tilt,
                            not_identifiable(at_start, options));
    result.condition_number = at_start.condition_number;
    result.reason = not_identifiable(at_start, options);
    return result;
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
                                  ? ceres::SPARSE_NORMAL_CHOLESKY
                                  : ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  // Ceres' own warnings ("Step failed to evaluate", where a step leaves an
  // exact condition's domain) went to stderr through glog; what matters of
  // a solve reaches the user as RefinementResult's reason and notes.
  solver.logging_type = ceres::SILENT;
  // A cost change of 1e-12 relative is far below what the estimate's std
  // can tell (the cost is chi^2 / 2 ~ residuals / 2); at 1e-16 a large
  // problem went on for 20 more iterations of rounding-level steps (RESULT
  // the same to 1e-11 std, docs/performance.md, "The 10-minute log").
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-16;
  solver.parameter_tolerance = 1e-16;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &cp, &summary);
  int iterations = static_cast<int>(summary.iterations.size()) - 1;
  std::size_t retired = 0;
  for (int round = 1; round < kMaxWeightRounds && !problem.exact.empty() &&
                      summary.termination_type == ceres::CONVERGENCE;
       ++round) {
    const std::vector<double> before = values;
    refresh_weights(problem, values);
    const std::size_t gone = retire_undefined(problem, values);
    retired += gone;
    result.samples -= gone;
    ceres::Solve(solver, &cp, &summary);
    iterations += static_cast<int>(summary.iterations.size()) - 1;
    double moved = 0.0;
    for (std::size_t b = 0; b < values.size(); ++b)
      if (problem.blocks[b].global)
        moved = std::max(moved, std::abs(values[b] - before[b]) / (1.0 + std::abs(before[b])));
    if (moved < kWeightsSettled) break;
  }
  if (retired > 0) {
    for (const refinement::ExactSample& e : problem.exact)
      if (e.retired) result.residuals -= static_cast<std::size_t>(e.residuals);
    result.notes.push_back(std::to_string(retired) +
                           " samples refined by their exact conditions left out: undefined at "
                           "a solution (the contact barely holds there)");
  }
  // Where the solver stopped, converged or not: the next linearisation point
  // of the tilt rounds.
  if (solved)
    for (std::size_t b = 0; b < problem.blocks.size(); ++b)
      if (problem.blocks[b].global) (*solved)[problem.blocks[b].name] = values[b];
  result.iterations = iterations;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  if (!result.converged) {
    result.reason = "the refinement did not converge: " + summary.message;
    if (problem.circle)
      return without_circle(states, poses, start, noise, options, tilt, result.reason);
    return result;
  }

  // The least-squares solution corrected to the instrumented one, which is
  // consistent under weak excitation (instrumented_solve.hpp).
  std::optional<refinement::InstrumentedSolve> instrumented;
  const std::vector<double> least_squares = values;
  if (options.instruments && refinement::instrumentable(problem)) {
    if (auto solve =
            refinement::instrumented_solve(problem, values, options.huber_scale, options.threads);
        solve.solved) {
      instrumented = std::move(solve);
    } else {
      result.notes.push_back("instruments not used: " + solve.reason + " (weighted least squares)");
    }
  }
  const refinement::Information info =
      refinement::fisher_information(problem, values, options.condition_limit, options.threads);
  result.condition_number = info.condition_number;
  if (info.covariance.size() == 0) {
    result.reason = not_identifiable(info, options);
    if (problem.circle)
      return without_circle(states, poses, start, noise, options, tilt, result.reason);
    return result;
  }
  std::vector<std::size_t> globals;
  for (std::size_t b = 0; b < problem.blocks.size(); ++b)
    if (problem.blocks[b].global) globals.push_back(b);
  // With exact conditions the stds come from the information at the
  // neighbours' poses (below), and ceres::Covariance at the noisy ones may
  // call rank deficient what a sample beside the edge of its condition's
  // domain makes ill-scaled (c4, 1 of 30 seeds of the probes).
  const Eigen::MatrixXd C =
      problem.exact.empty() ? ceres_covariance(cp, values, globals) : Eigen::MatrixXd();
  if (problem.exact.empty() && C.size() == 0) {
    result.reason = "not identifiable: ceres::Covariance found the problem rank deficient";
    return result;
  }
  result.chi2 = chi_square(problem, values);
  result.dof = static_cast<double>(result.residuals) - static_cast<double>(result.unknowns);
  if (result.dof > 0 && result.chi2 > options.misfit_limit * result.dof) {
    result.fits = false;
    result.notes.push_back(
        "the contact models do not fit the data: chi2/dof = " +
        std::to_string(result.chi2 / result.dof) + " (limit " +
        std::to_string(options.misfit_limit) +
        "); the segmentation or the task network is likely wrong, and no estimate of this run "
        "can be trusted");
  }
  if (result.dof > 0 && result.chi2 > result.dof + 3.0 * std::sqrt(2.0 * result.dof)) {
    result.std_scale = std::sqrt(result.chi2 / result.dof);
    result.notes.push_back("the residuals exceed the noise model (chi2/dof = " +
                           std::to_string(result.chi2 / result.dof) +
                           "): the stds are scaled by sqrt(chi2/dof)");
  }
  for (std::size_t i = 0; i < globals.size(); ++i) {
    const std::size_t b = globals[i];
    const auto ii = static_cast<Eigen::Index>(i), bb = static_cast<Eigen::Index>(b);
    RefinedParameter p;
    p.value = values[b];
    // With exact conditions, ceres::Covariance's Jacobian is the one at the
    // noisy poses, which overstates what the data say (crlb.cpp); the
    // information at the neighbours' poses is the std then.
    const double variance = problem.exact.empty() ? C(ii, ii) : info.covariance(bb, bb);
    p.std = result.std_scale * std::sqrt(std::max(0.0, variance));
    if (instrumented)
      p.std = std::sqrt(
          std::max({0.0, result.std_scale * result.std_scale * instrumented->covariance(bb, bb),
                    instrumented->empirical(bb, bb)}));
    p.crlb_std = std::sqrt(std::max(0.0, info.covariance(bb, bb)));
    p.start = problem.blocks[b].value;
    if (!(p.crlb_std <= options.max_std)) {
      result.notes.push_back(problem.blocks[b].name + " not identifiable: Cramér-Rao std " +
                             std::to_string(p.crlb_std) + " m");
      continue;
    }
    result.parameters[problem.blocks[b].name] = p;
  }
  if (problem.circle)
    if (const std::string loose = circle_not_pinned(result, start, options); !loose.empty())
      return without_circle(states, poses, start, noise, options, tilt, loose);
  if (instrumented) {
    // How far the instruments moved the answer: a few std means least
    // squares was biased here (weak excitation).
    double moved = 0.0;
    std::string which;
    for (std::size_t b : globals) {
      const auto it = result.parameters.find(problem.blocks[b].name);
      if (it == result.parameters.end() || !(it->second.std > 0.0)) continue;
      const double m = std::abs(values[b] - least_squares[b]) / it->second.std;
      if (m >= moved) {
        moved = m;
        which = it->first;
      }
    }
    std::ostringstream note;
    note << "instrumented (the neighbours' "
         << (problem.exact.empty()     ? "rows"
             : problem.samples.empty() ? "poses"
                                       : "rows and poses")
         << " as instruments, " << instrumented->iterations << " steps): " << std::setprecision(2)
         << moved << " std from the weighted least-squares solution at most (" << which << ")";
    result.notes.push_back(note.str());
  }
  add_derived(problem, values, info.covariance, start, options, result);
  result.identifiable = !result.parameters.empty();
  if (!result.identifiable) result.reason = "not identifiable: no parameter within max_std";
  return result;
}

// Rounds of relinearisation at most; each solves the whole problem again.
// From the rigid start the angles settle in 3-5 (Gauss-Newton on the angles
// through the rows' derivatives, the pivot contracting by ~the tilt).
constexpr int kMaxTiltRounds = 8;
// Changes of the angles and the pivot below this share of their Cramér-Rao
// std end the rounds: what is left moves no estimate.
constexpr double kSettledShareOfStd = 1e-3;

// Why a tilt model cannot be used (empty when it can): the run is not
// identifiable, or an angle's Cramér-Rao std exceeds the limit.
std::string tilt_trouble(const RefinementResult& r, const refinement::TiltModel& tilt,
                         const RefinementOptions& options) {
  if (!r.identifiable || !r.converged) return r.reason;
  for (std::size_t k = 0; k < refinement::kTiltAngles; ++k) {
    if (!tilt.free[k]) continue;
    const auto it = r.parameters.find(refinement::kTiltNames[k]);
    if (it == r.parameters.end()) return refinement::kTiltNames[k] + " not identifiable";
    if (!(it->second.crlb_std <= options.max_tilt_std))
      return refinement::kTiltNames[k] + " not identifiable: Cramér-Rao std " +
             std::to_string(it->second.crlb_std) + " rad (limit " +
             std::to_string(options.max_tilt_std) + ")";
  }
  return {};
}

// Solves with the tilt angles free, relinearising the rows at the angles and
// the environment pivot found, until they stop moving. At the end the pivot
// is the refined point named by tilt_pivot, so that point's coordinates are
// the same in the tilted environment and in W.
RefinementResult refine_tilted(const std::vector<StateModel>& states,
                               const std::vector<std::vector<PoseMatrix>>& poses,
                               const EstimationResult& start, const PoseCovarianceAt& noise,
                               const RefinementOptions& options, refinement::TiltModel tilt) {
  RefinementResult r;
  double moved = 0.0;
  for (int round = 1; round <= kMaxTiltRounds; ++round) {
    std::map<std::string, double> solved;
    r = refine_at(states, poses, start, noise, options, tilt, &solved);
    r.tilt_rounds = round;
    // A round that stopped short (far from the linearisation point the
    // linearised rows are off, and the solver can crawl) still gives the next
    // point; only the last round's result is the answer.
    const bool stopped_short = !r.converged && round < kMaxTiltRounds &&
                               solved.count(refinement::kTiltNames[tilt.free[0] ? 0 : 2]);
    if (!stopped_short && !tilt_trouble(r, tilt, options).empty()) return r;
    // moved: the largest change in units of the settling tolerance (in the
    // rounds that stopped short, of its value: they always go on).
    moved = stopped_short ? std::numeric_limits<double>::infinity() : 0.0;
    const auto change = [&](const std::string& name, double& at) {
      const auto it = r.parameters.find(name);
      const auto s = solved.find(name);
      if (s == solved.end()) return;  // not refined: it stays
      if (it != r.parameters.end())
        moved =
            std::max(moved, std::abs(s->second - at) / (kSettledShareOfStd * it->second.crlb_std));
      at = s->second;
    };
    for (std::size_t k = 0; k < refinement::kTiltAngles; ++k)
      if (tilt.free[k]) change(refinement::kTiltNames[k], tilt.angles[k]);
    if (tilt.free[2] || tilt.free[3])
      for (int a = 0; a < 3; ++a)
        change(options.tilt_pivot[static_cast<std::size_t>(a)], tilt.pivot(a));
    if (!(moved >= 1.0)) return r;
  }
  r.notes.push_back("the tilt angles had not settled after " + std::to_string(kMaxTiltRounds) +
                    " rounds of relinearisation (last change " + std::to_string(moved) +
                    " x the tolerance)");
  return r;
}

RefinementResult refine_model(const std::vector<StateModel>& states,
                              const std::vector<std::vector<PoseMatrix>>& poses,
                              const EstimationResult& start, const PoseCovarianceAt& noise,
                              const RefinementOptions& options) {
  if (!options.grasp_tilt && !options.environment_tilt)
    return refine_at(states, poses, start, noise, options, {});
  if (options.exact_conditions) {
    // Not built (the task check refuses the pair): see check_exact_conditions.
    RefinementOptions by_rows = options;
    by_rows.exact_conditions = false;
    RefinementResult r = refine(states, poses, start, noise, by_rows);
    r.notes.insert(r.notes.begin(),
                   "the exact conditions are not combined with the tilts in this version: "
                   "refined by rows");
    return r;
  }
  std::vector<std::string> notes;
  refinement::TiltModel tilt;
  tilt.free = {options.grasp_tilt, options.grasp_tilt, options.environment_tilt,
               options.environment_tilt};
  if (options.environment_tilt) {
    tilt.angles[2] = options.initial_tilt[2];
    tilt.angles[3] = options.initial_tilt[3];
    std::string missing;
    for (std::size_t a = 0; a < 3; ++a) {
      const auto it = start.parameters.find(options.tilt_pivot[a]);
      if (it == start.parameters.end())
        missing += (missing.empty() ? "" : ", ") + options.tilt_pivot[a];
      else
        tilt.pivot(static_cast<Eigen::Index>(a)) = it->second.value;
    }
    if (!missing.empty()) {
      notes.push_back("environment tilt not refined: the pivot's parameters (" + missing +
                      ") have no two-pass value");
      tilt.free[2] = tilt.free[3] = false;
      tilt.angles[2] = tilt.angles[3] = 0.0;
    }
  }
  if (options.grasp_tilt) {
    tilt.angles[0] = options.initial_tilt[0];
    tilt.angles[1] = options.initial_tilt[1];
  }
  // The requested model, then (when both were asked for) each tilt alone,
  // then the rigid model: the first whose angles the data determines.
  std::vector<refinement::TiltModel> candidates = {tilt};
  if (tilt.free[0] && tilt.free[2]) {
    refinement::TiltModel grasp_only = tilt, environment_only = tilt;
    grasp_only.free[2] = grasp_only.free[3] = false;
    environment_only.free[0] = environment_only.free[1] = false;
    environment_only.angles[0] = environment_only.angles[1] = 0.0;
    candidates.push_back(grasp_only);
    candidates.push_back(environment_only);
  }
  for (const refinement::TiltModel& candidate : candidates) {
    if (!candidate.any_free()) continue;
    RefinementResult r = refine_tilted(states, poses, start, noise, options, candidate);
    const std::string why = tilt_trouble(r, candidate, options);
    if (why.empty()) {
      r.notes.insert(r.notes.begin(), notes.begin(), notes.end());
      return r;
    }
    std::string which;
    for (std::size_t k = 0; k < refinement::kTiltAngles; k += 2)
      if (candidate.free[k])
        which += std::string(which.empty() ? "" : " and ") + (k == 0 ? "grasp" : "environment");
    notes.push_back("refined without the " + which + " tilt: " + why);
  }
  // A start in a tilted environment's axes (a tilt search's) stays there:
  // the rigid model of those axes, not of W's.
  refinement::TiltModel held = tilt;
  held.free = {};
  held.angles[0] = held.angles[1] = 0.0;
  if (held.angles[2] != 0.0 || held.angles[3] != 0.0)
    notes.push_back("the environment tilt is held at its start (" + std::to_string(held.angles[2]) +
                    ", " + std::to_string(held.angles[3]) + " rad)");
  RefinementResult rigid = refine_at(states, poses, start, noise, options, held);
  rigid.notes.insert(rigid.notes.begin(), notes.begin(), notes.end());
  return rigid;
}

// A state with segments in `start` that has only exact conditions (c4).
bool rowless(const StateModel& state, const EstimationResult& start) {
  for (const StateEstimate& e : start.states)
    if (e.state == state.name) return !e.segments.empty() && state.only_exact_conditions();
  return false;
}

}  // namespace

RefinementResult refine(const std::vector<StateModel>& states,
                        const std::vector<std::vector<PoseMatrix>>& poses,
                        const EstimationResult& start, const PoseCovarianceAt& noise,
                        const RefinementOptions& options) {
  // A state with only exact conditions is defined only near its contact
  // (c4: where the tip rim crosses the surface plane). From the two-pass
  // start, a few tenths of a millimetre off in L and h, the solve stepped
  // where some of its samples were undefined and stalled (2 of 30 seeds of
  // the c4 probes). So the other states are refined first and it joins
  // from their answer, within a few of their stds of the final one.
  std::vector<StateModel> with_rows;
  for (const StateModel& s : states)
    if (!rowless(s, start)) with_rows.push_back(s);
  if (with_rows.size() == states.size() || with_rows.empty() || options.exact_conditions ||
      options.grasp_tilt || options.environment_tilt)
    return refine_model(states, poses, start, noise, options);
  const RefinementResult first = refine_model(with_rows, poses, start, noise, options);
  if (!first.identifiable) return refine_model(states, poses, start, noise, options);
  EstimationResult warm = start;
  for (const auto& [name, p] : first.parameters) {
    const auto it = warm.parameters.find(name);
    if (it != warm.parameters.end()) it->second.value = p.value;
  }
  if (warm.circle) {
    const auto refined = [&](const std::string& name, double& value) {
      if (const auto it = first.parameters.find(name); it != first.parameters.end())
        value = it->second.value;
    };
    refined(options.circle_center_x, warm.circle->center.x());
    refined(options.circle_center_y, warm.circle->center.y());
    refined(options.circle_radius, warm.circle->radius);
  }
  RefinementResult result = refine_model(states, poses, warm, noise, options);
  for (auto& [name, p] : result.parameters) {
    const auto it = start.parameters.find(name);
    if (it != start.parameters.end()) p.start = it->second.value;
  }
  result.notes.insert(result.notes.begin(),
                      "the states with only exact conditions joined from the refinement of the "
                      "others");
  return result;
}

}  // namespace contactid
