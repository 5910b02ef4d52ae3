#include "contactid/estimate/labelled_estimation.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <tuple>

#include "contactid/errors.hpp"
#include "contactid/fit/circle_fit.hpp"
#include "contactid/parallel/parallel_for.hpp"
#include "derived_rows.hpp"

namespace contactid {

namespace {

// Above this the rim points cover too few directions for a circle (a quarter
// arc is ~19, two opposite clusters are singular).
constexpr double kMaxCircleCondition = 1e3;

struct Context {
  const std::vector<std::vector<PoseMatrix>>& poses;
  std::vector<std::size_t> sample_offset;  // global sample id of each input's first sample
};

SegmentPoses segment_poses(const Context& ctx, const Segment& seg, std::size_t first,
                           std::size_t count) {
  const auto& p = ctx.poses[seg.input];
  return SegmentPoses{std::span<const PoseMatrix>(p.data() + first, count),
                      ctx.sample_offset[seg.input] + first};
}

// The bound `value` of parameter `name` violates, or nullopt.
std::optional<std::string> implausible(const EstimationOptions& options, const std::string& name,
                                       double value) {
  // A non-finite value is not offered anyway (offer() skips it).
  if (!std::isfinite(value) || within_bounds(options, name, value)) return std::nullopt;
  const auto it = options.bounds.find(name);
  return name + " = " + std::to_string(value) + " outside its plausible range [" +
         std::to_string(it->second.first) + ", " + std::to_string(it->second.second) + "]";
}

void offer(EstimationResult& result, const std::string& name, const ParameterEstimate& p) {
  if (!std::isfinite(p.value) || !std::isfinite(p.std)) return;
  auto it = result.parameters.find(name);
  if (it == result.parameters.end() || p.std < it->second.std) result.parameters[name] = p;
}

// The per-window estimates of every state's segments, in state, segment and
// window order; each window is solved on its own (in parallel), from its
// segment's rows evaluated once (each sample is in W / stride windows, 30
// at the defaults: their plugin calls were ~2% of a 1 kHz run, callgrind;
// assembling each window's blocks, about 4%, is still done per window).
void estimate_windows(const Context& ctx, const std::vector<StateModel>& states,
                      const EstimationOptions& options, EstimationResult& result) {
  const std::size_t W = options.window;
  if (W == 0) return;
  for (const auto& state : states) {
    if (state.contacts.empty()) continue;
    for (std::size_t i = 0; i < result.segments.size(); ++i) {
      const Segment& seg = result.segments[i];
      if (seg.state != state.name || seg.size() < W) continue;
      std::vector<std::size_t> firsts;
      for (std::size_t first = seg.first; first + W <= seg.last + 1; first += options.window_stride)
        firsts.push_back(first);
      const StateRowsAlong along(state, segment_poses(ctx, seg, seg.first, seg.size()).poses);
      std::vector<WindowEstimate> out(firsts.size());
      parallel_for(firsts.size(), options.threads, [&](std::size_t j) {
        const std::size_t first = firsts[j];
        const BlockSystem sys = build_state_blocks(state, along, first - seg.first, W,
                                                   ctx.sample_offset[seg.input] + first);
        const Solution sol = solve_system(sys, options.window_solve);
        WindowEstimate& w = out[j];
        w.state = state.name;
        w.segment = i;
        w.t_center = 0.5 * (ctx.poses[seg.input][first].t + ctx.poses[seg.input][first + W - 1].t);
        w.identifiable = sol.identifiable;
        w.r2 = sol.r2;
        w.condition_number = sol.condition_number;
        w.unknowns = sol.unknowns;
        if (sol.identifiable) {
          w.value = sol.x;
          w.std = sol.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
        }
      });
      result.windows.insert(result.windows.end(), std::make_move_iterator(out.begin()),
                            std::make_move_iterator(out.end()));
    }
  }
}

// The segments of `state` and their poses, for pass 1.
StateEstimate state_segments(const Context& ctx, const StateModel& state,
                             const EstimationResult& result, std::vector<SegmentPoses>& parts) {
  StateEstimate est;
  est.state = state.name;
  for (std::size_t i = 0; i < result.segments.size(); ++i) {
    const Segment& seg = result.segments[i];
    if (seg.state != state.name) continue;
    est.segments.push_back(i);
    parts.push_back(segment_poses(ctx, seg, seg.first, seg.size()));
  }
  return est;
}

// Pass 1: the state's unknowns from its own segments alone (est.solution,
// solved by the caller) offered as the parameters' values. `rejection` is
// set to the violated bound when the state gives no parameter.
void adopt_first_pass(const StateModel& state, StateEstimate& est, EstimationResult& result,
                      const EstimationOptions& options, std::string& rejection) {
  est.first_pass = est.solution;
  if (!est.solution.identifiable) return;
  const auto globals = state.global_parameters();
  for (std::size_t g = 0; g < globals.size(); ++g)
    if (auto why = implausible(options, globals[g], est.solution.x(static_cast<Eigen::Index>(g)))) {
      result.notes.push_back("state " + state.name + " gives no parameter: " + *why);
      rejection = *why;
      return;
    }
  for (std::size_t g = 0; g < globals.size(); ++g)
    offer(result, globals[g],
          {est.solution.x(static_cast<Eigen::Index>(g)), est.solution.std_of(g), state.name});
}

// Covariance of the fixed values, keeping the correlations of values that
// come from one state.
Eigen::MatrixXd fixed_covariance(const std::vector<std::string>& names,
                                 const EstimationResult& result) {
  const auto k = static_cast<Eigen::Index>(names.size());
  // The solution a value was taken from: its covariance holds the value's
  // correlation with the other unknowns of that solution, including, for a
  // second pass, the values it held fixed (propagated cross terms).
  auto origin = [&](const ParameterEstimate& p) -> const Solution* {
    for (const auto& st : result.states)
      if (st.state == p.source) {
        const Solution& sol = p.pass == 2 ? st.solution : st.first_pass;
        return sol.identifiable ? &sol : nullptr;
      }
    return nullptr;
  };
  auto same_origin = [](const ParameterEstimate& a, const ParameterEstimate& b) {
    return a.source == b.source && a.pass == b.pass;
  };
  auto fixed_in = [&](const ParameterEstimate& p, const std::string& name) {
    for (const auto& st : result.states)
      if (st.state == p.source && p.pass == 2)
        return std::find(st.fixed.begin(), st.fixed.end(), name) != st.fixed.end();
    return false;
  };
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(k, k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b) {
      const auto& pa = result.parameters.at(names[a]);
      const auto& pb = result.parameters.at(names[b]);
      if (a == b) {
        C(a, a) = pa.std * pa.std;
        continue;
      }
      for (const auto& [p, q, other] : {std::tuple{&pa, &pb, names[b]}, {&pb, &pa, names[a]}}) {
        const Solution* sol = origin(*p);
        if (!sol || !(same_origin(*p, *q) || fixed_in(*p, other))) continue;
        const int ia = sol->index_of(p == &pa ? names[a] : names[b]), ib = sol->index_of(other);
        if (ia >= 0 && ib >= 0) {
          C(a, b) = sol->covariance(ia, ib);
          break;
        }
      }
    }
  return C;
}

// Pass 2 (paper 4.4): the parameters another state determines better are
// fixed at that state's values; the rest is re-estimated, and the fixed
// values' uncertainty is carried into the covariance (-G A_f C_f A_f^T G^T).
void second_pass(const StateModel& state, StateEstimate& est,
                 const std::vector<SegmentPoses>& parts, const EstimationResult& result,
                 const EstimationOptions& options) {
  const BlockSystem sys = build_state_blocks(state, parts);
  std::vector<Eigen::Index> fixed, free;
  std::vector<std::string> fixed_names;
  const auto globals = state.global_parameters();
  for (Eigen::Index j = 0; j < sys.cols; ++j) {
    const auto& name = sys.unknowns[static_cast<std::size_t>(j)];
    const bool global = static_cast<std::size_t>(j) < globals.size();
    auto it = result.parameters.find(name);
    if (global && it != result.parameters.end() && it->second.source != state.name) {
      fixed.push_back(j);
      fixed_names.push_back(name);
    } else {
      free.push_back(j);
    }
  }
  if (fixed.empty() || free.empty()) return;
  const auto nf = static_cast<Eigen::Index>(free.size());
  const auto nx = static_cast<Eigen::Index>(fixed.size());
  Eigen::VectorXd xf(nx);
  for (Eigen::Index k = 0; k < nx; ++k) xf(k) = result.parameters.at(fixed_names[k]).value;
  const Eigen::MatrixXd Af = dense_columns(sys, fixed);
  BlockSystem reduced = with_columns(sys, free);
  reduced.b = sys.b - Af * xf;
  const Solution r = solve_system(reduced, options.solve);

  Solution full = r;
  full.unknowns = sys.unknowns;
  if (r.identifiable) {
    const Eigen::MatrixXd K = estimate_gain(reduced, options.solve, Af);
    const Eigen::MatrixXd Cf = fixed_covariance(fixed_names, result);
    const auto n = sys.cols;
    full.x.resize(n);
    full.covariance = Eigen::MatrixXd::Zero(n, n);
    const Eigen::MatrixXd Cff = r.covariance + K * Cf * K.transpose();
    const Eigen::MatrixXd Cfx = -K * Cf;
    for (Eigen::Index a = 0; a < nf; ++a) {
      full.x(free[a]) = r.x(a);
      for (Eigen::Index b = 0; b < nf; ++b) full.covariance(free[a], free[b]) = Cff(a, b);
      for (Eigen::Index b = 0; b < nx; ++b)
        full.covariance(free[a], fixed[b]) = full.covariance(fixed[b], free[a]) = Cfx(a, b);
    }
    for (Eigen::Index a = 0; a < nx; ++a) {
      full.x(fixed[a]) = xf(a);
      for (Eigen::Index b = 0; b < nx; ++b) full.covariance(fixed[a], fixed[b]) = Cf(a, b);
    }
  } else {
    for (const auto& d : r.unidentifiable) full.unidentifiable.push_back(d);
  }
  est.fixed = fixed_names;
  est.solution = full;
}

// The window constants given the globals: their covariance were the globals
// exact (C) and their sensitivity to the globals (K = -G A_g).
struct ConditionalModel {
  bool valid = false;
  Eigen::Index global_count = 0;
  Eigen::MatrixXd K, C;
};

ConditionalModel conditional_model(const StateModel& state, const std::vector<SegmentPoses>& parts,
                                   const Solution& sol, const EstimationOptions& options) {
  ConditionalModel out;
  const BlockSystem sys = build_state_blocks(state, parts);
  const auto g = static_cast<Eigen::Index>(state.global_parameters().size());
  const Eigen::Index l = sys.cols - g;
  if (l <= 0) return out;
  std::vector<Eigen::Index> global_columns(static_cast<std::size_t>(g)),
      local_columns(static_cast<std::size_t>(l));
  std::iota(global_columns.begin(), global_columns.end(), Eigen::Index{0});
  std::iota(local_columns.begin(), local_columns.end(), g);
  const Eigen::MatrixXd Ag = dense_columns(sys, global_columns);
  BlockSystem reduced = with_columns(sys, local_columns);
  reduced.b = sys.b - Ag * sol.x.head(g);
  const Solution r = solve_system(reduced, options.solve);
  if (!r.identifiable) return out;
  out.valid = true;
  out.global_count = g;
  out.K = -estimate_gain(reduced, options.solve, Ag);
  out.C = r.covariance;
  return out;
}

// Offers every global parameter a state re-estimated in pass 2 (free there,
// with its propagated std) where that std beats the current one; a state
// rejected in pass 1 (`rejections`) is not the contact it claims, and its
// second pass gives nothing either. True when a value changed.
bool adopt_second_pass(const std::vector<StateModel>& states, const std::vector<std::size_t>& index,
                       const std::vector<std::string>& rejections, EstimationResult& result,
                       const EstimationOptions& options) {
  bool changed = false;
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (index[k] == SIZE_MAX || !rejections[k].empty()) continue;
    const StateEstimate& est = result.states[index[k]];
    if (est.fixed.empty() || !est.solution.identifiable) continue;
    for (const auto& name : states[k].global_parameters()) {
      if (std::find(est.fixed.begin(), est.fixed.end(), name) != est.fixed.end()) continue;
      const int j = est.solution.index_of(name);
      if (j < 0) continue;
      const ParameterEstimate p{est.solution.x(j), est.solution.std_of(static_cast<std::size_t>(j)),
                                states[k].name, 2};
      if (implausible(options, name, p.value) || !std::isfinite(p.std)) continue;
      auto it = result.parameters.find(name);
      if (it != result.parameters.end() && !(p.std < 0.999 * it->second.std)) continue;
      result.parameters[name] = p;
      changed = true;
    }
  }
  return changed;
}

// Derived quantities, environment points and the diametric circle of a
// state's final estimate. A state rejected in pass 1 (`rejection`, the
// violated bound) keeps its derived values for its own report but offers
// none, and gives no point: its pass-2 rim points are as wrong as its first
// pass (a wrong segmentation fed a circle of 0.82 +- 0.026 mm radius against
// a 5.5 mm hole), yet their covariance is as small as a right state's.
void finish_state(const StateModel& state, StateEstimate& est,
                  const std::vector<SegmentPoses>& parts, const std::string& rejection,
                  EstimationResult& result, const EstimationOptions& options,
                  std::vector<CircleEstimate>& diametric) {
  const std::size_t segment_count = parts.size();
  const Solution& sol = est.solution;
  if (state.only_exact_conditions()) {
    result.notes.push_back("state " + state.name +
                           ": no rows, only exact conditions: no two-pass estimate (the "
                           "refinement uses them)");
    return;
  }
  if (!sol.identifiable) {
    std::string note = "state " + state.name + ": not identifiable: " + sol.reason;
    for (const auto& d : sol.unidentifiable) note += "; direction " + d;
    result.notes.push_back(note);
    return;
  }
  const StateLayout layout = state_layout(state, segment_count);
  // Derived quantities: per segment, then one combined estimate per name.
  std::map<std::string, std::vector<DerivedRow>> by_name;
  for (std::size_t s = 0; s < segment_count; ++s)
    for (std::size_t c = 0; c < state.contacts.size(); ++c)
      for (auto& row : derived_rows(state, layout, sol, s, c)) {
        const double var = row.gradient * sol.covariance * row.gradient.transpose();
        est.derived.push_back({row.name, state.contacts[c].name, s, row.value, std::sqrt(var)});
        by_name[row.name].push_back(std::move(row));
      }
  if (!by_name.empty() && !rejection.empty())
    result.notes.push_back("state " + state.name +
                           ": derived values not used: its first pass is implausible (" +
                           rejection + ")");
  for (const auto& [name, rows] : by_name) {
    if (!rejection.empty()) break;
    const ParameterEstimate p = combine(rows, sol.covariance, state.name);
    if (auto why = implausible(options, name, p.value))
      result.notes.push_back("state " + state.name + ": derived " + *why + ", not used");
    else
      offer(result, name, p);
  }

  // Environment points with the requested label, and the diametric circle of
  // a segment that holds two of them (e.g. c23: near rim and far wall).
  std::size_t local = 0;
  std::vector<std::pair<std::size_t, std::size_t>> point_cols;  // (x col, y col) per contact
  std::vector<std::size_t> point_contacts;
  for (std::size_t c = 0; c < state.contacts.size(); ++c) {
    const BoundContact& contact = state.contacts[c];
    const char* label = contact.descriptor().point_label;
    const int ix = contact.constant_index("x"), iy = contact.constant_index("y");
    if (label && options.point_label == label && ix >= 0 && iy >= 0) {
      point_cols.emplace_back(local + static_cast<std::size_t>(ix),
                              local + static_cast<std::size_t>(iy));
      point_contacts.push_back(c);
    }
    local += contact.constant_coordinates.size();
  }
  if (point_cols.empty()) return;
  if (!rejection.empty()) {
    result.notes.push_back("state " + state.name + ": its " +
                           std::to_string(point_cols.size() * segment_count) + " " +
                           options.point_label +
                           " points are left out of the circle: its first pass is implausible (" +
                           rejection + "), so its segments are evidently not that contact");
    return;
  }
  const ConditionalModel cond = conditional_model(state, parts, sol, options);
  for (std::size_t s = 0; s < segment_count; ++s) {
    std::vector<Eigen::Index> cols;
    for (std::size_t k = 0; k < point_cols.size(); ++k) {
      const auto cx = static_cast<Eigen::Index>(layout.local_column(s, point_cols[k].first));
      const auto cy = static_cast<Eigen::Index>(layout.local_column(s, point_cols[k].second));
      EnvironmentPoint pt;
      pt.state = state.name;
      pt.contact = state.contacts[point_contacts[k]].name;
      pt.segment = est.segments[s];
      pt.point = Eigen::Vector2d(sol.x(cx), sol.x(cy));
      pt.covariance << sol.covariance(cx, cx), sol.covariance(cx, cy), sol.covariance(cy, cx),
          sol.covariance(cy, cy);
      if (cond.valid) {
        const Eigen::Index lx = cx - cond.global_count, ly = cy - cond.global_count;
        for (Eigen::Index g = 0; g < cond.global_count; ++g)
          pt.sensitivity[sol.unknowns[static_cast<std::size_t>(g)]] =
              Eigen::Vector2d(cond.K(lx, g), cond.K(ly, g));
        pt.conditional_covariance << cond.C(lx, lx), cond.C(lx, ly), cond.C(ly, lx), cond.C(ly, ly);
      } else {
        pt.conditional_covariance = pt.covariance;
      }
      result.points.push_back(pt);
      cols.push_back(cx);
      cols.push_back(cy);
    }
    if (cols.size() == 4) {
      // Centre = midpoint, radius = half the distance: valid when the two
      // points are diametrically opposite (the peg's tilt plane contains the
      // hole axis, the tangency variants' own assumption).
      const Eigen::Vector2d P(sol.x(cols[0]), sol.x(cols[1])), Q(sol.x(cols[2]), sol.x(cols[3]));
      const Eigen::Vector2d d = Q - P;
      const double dist = d.norm();
      Eigen::Matrix<double, 3, 4> J = Eigen::Matrix<double, 3, 4>::Zero();
      J(0, 0) = J(0, 2) = 0.5;
      J(1, 1) = J(1, 3) = 0.5;
      J.block<1, 2>(2, 0) = -0.5 * d.transpose() / dist;
      J.block<1, 2>(2, 2) = 0.5 * d.transpose() / dist;
      Eigen::Matrix4d C;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) C(a, b) = sol.covariance(cols[a], cols[b]);
      CircleEstimate circle;
      circle.method = "diametric";
      circle.center = 0.5 * (P + Q);
      circle.radius = 0.5 * dist;
      circle.covariance = J * C * J.transpose();
      circle.points = 2;
      diametric.push_back(circle);
    }
  }
}

// Covariance of the geometric circle fit from the points' error model: the
// points share the errors of the global parameters (a wrong peg radius moves
// every rim point radially), which the fit's own residual scatter cannot see.
// First order: d(c, R) = -(J^T J)^-1 J^T dr, dr_i = u_i^T dp_i with u_i the
// unit radial direction and J_i = (-u_i^T, -1).
//
// The fit's residuals then test the model: their expected sum of squares is
// tr(M Sigma_r), with M = I - J (J^T J)^-1 J^T the residual maker and
// Sigma_r the radial covariance of the points (independent part plus the
// shared global part: a peg radius error moves c2 and c3 rim points in
// opposite directions, which the circle does not absorb). Only a sum beyond
// that is misfit the model does not know (correlations inside a segment,
// unmodelled geometry), and it scales the independent part.
Eigen::Matrix3d propagated_circle_covariance(const EstimationResult& result,
                                             const Eigen::Vector2d& center, double radius) {
  const auto n = static_cast<Eigen::Index>(result.points.size());
  Eigen::MatrixXd J(n, 3);
  std::vector<Eigen::Vector2d> u(static_cast<std::size_t>(n));
  Eigen::VectorXd residual(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d d = result.points[i].point - center;
    u[i] = d.normalized();
    residual(i) = d.norm() - radius;
    J.row(i) << -u[i].x(), -u[i].y(), -1.0;
  }
  const Eigen::Matrix3d JtJ_inv = (J.transpose() * J).inverse();
  // T_i = d(c, R)/d p_i, 3 x 2.
  std::vector<Eigen::Matrix<double, 3, 2>> T(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) T[i] = -JtJ_inv * J.row(i).transpose() * u[i].transpose();

  // A global without an estimate has no std: the points' shared error
  // through it is unknown, and leaving it out would understate the circle's
  // covariance, so there is no covariance (and no fit) to report.
  std::vector<std::string> globals;
  for (const auto& p : result.points)
    for (const auto& [g, k] : p.sensitivity) {
      if (std::find(globals.begin(), globals.end(), g) != globals.end()) continue;
      if (!result.parameters.count(g))
        throw NotIdentifiable("the points of state " + p.state + " depend on " + g +
                              ", which has no estimate (its std is unknown, and so would be "
                              "the circle's covariance)");
      globals.push_back(g);
    }
  const auto G = static_cast<Eigen::Index>(globals.size());
  const Eigen::MatrixXd Cg = fixed_covariance(globals, result);
  Eigen::Matrix3d independent = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(3, G);
  Eigen::MatrixXd radial_sensitivity = Eigen::MatrixXd::Zero(n, G);
  Eigen::VectorXd radial_variance(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = result.points[i];
    independent += T[i] * p.conditional_covariance * T[i].transpose();
    radial_variance(i) = u[i].dot(p.conditional_covariance * u[i]);
    for (Eigen::Index g = 0; g < G; ++g) {
      auto it = p.sensitivity.find(globals[static_cast<std::size_t>(g)]);
      if (it == p.sensitivity.end()) continue;
      S.col(g) += T[i] * it->second;
      radial_sensitivity(i, g) = u[i].dot(it->second);
    }
  }
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - J * JtJ_inv * J.transpose();
  const Eigen::MatrixXd radial_covariance =
      Eigen::MatrixXd(radial_variance.asDiagonal()) +
      radial_sensitivity * Cg * radial_sensitivity.transpose();
  const double expected = (M * radial_covariance).trace();
  const double observed = residual.squaredNorm();
  const double misfit = expected > 0.0 ? std::max(1.0, observed / expected) : 1.0;
  return misfit * independent + S * Cg * S.transpose();
}

void fit_environment_circle(EstimationResult& result, const EstimationOptions& options,
                            const std::vector<CircleEstimate>& diametric) {
  if (options.circle_radius.empty()) return;
  std::vector<Eigen::Vector2d> pts;
  for (const auto& p : result.points) pts.push_back(p.point);
  std::optional<CircleEstimate> best;
  if (pts.size() >= 3) {
    try {
      const CircleFitResult fit = fit_circle(pts);
      // Points from one or two headings determine no circle: the fit's own
      // condition number (rows (cos phi, sin phi, 1)) says so long before it
      // is singular; a fit without a covariance is no estimate either.
      if (!(fit.condition_number < kMaxCircleCondition) || !fit.covariance.allFinite())
        throw NotIdentifiable("condition number " + std::to_string(fit.condition_number) +
                              " (rim points from too few headings)");
      CircleEstimate c;
      c.method = "circle_fit";
      c.center = fit.center;
      c.radius = fit.radius;
      c.covariance = propagated_circle_covariance(result, fit.center, fit.radius);
      c.rms = fit.rms;
      c.points = fit.point_count;
      best = c;
    } catch (const NotIdentifiable& e) {
      result.notes.push_back(std::string("circle fit through the ") + options.point_label +
                             " points: " + e.what());
    }
  }
  if (!best) {
    for (const auto& d : diametric)
      if (!best || d.covariance(2, 2) < best->covariance(2, 2)) best = d;
    if (best)
      result.notes.push_back("circle from two diametrically opposite " + options.point_label +
                             " points of one segment (assumes the peg leaned towards the hole "
                             "centre); rim points from several headings give a proper fit");
  }
  if (!best) {
    result.notes.push_back(pts.size() < 3
                               ? "no circle: fewer than 3 " + options.point_label + " points"
                               : "no circle: the fit was refused (above) and no segment holds two "
                                 "diametrically opposite " +
                                     options.point_label + " points");
    return;
  }
  result.circle = best;
  const std::string source = best->method == "circle_fit" ? "circle_fit" : "circle_diametric";
  result.parameters[options.circle_center_x] = {best->center.x(), std::sqrt(best->covariance(0, 0)),
                                                source};
  result.parameters[options.circle_center_y] = {best->center.y(), std::sqrt(best->covariance(1, 1)),
                                                source};
  result.parameters[options.circle_radius] = {best->radius, std::sqrt(best->covariance(2, 2)),
                                              source};
}

}  // namespace

bool within_bounds(const EstimationOptions& options, const std::string& name, double value) {
  const auto it = options.bounds.find(name);
  return std::isfinite(value) &&
         (it == options.bounds.end() || (value >= it->second.first && value <= it->second.second));
}

EstimationResult estimate_segments(const std::vector<StateModel>& states,
                                   const std::vector<std::vector<PoseMatrix>>& poses,
                                   std::vector<Segment> segments,
                                   const EstimationOptions& options) {
  Context ctx{poses, {}};
  std::size_t offset = 0;
  for (const auto& p : poses) {
    ctx.sample_offset.push_back(offset);
    offset += p.size();
  }
  EstimationResult result;
  result.segments = std::move(segments);
  std::set<std::string> unknown_labels;
  for (const auto& seg : result.segments)
    if (std::none_of(states.begin(), states.end(),
                     [&](const StateModel& m) { return m.name == seg.state; }))
      unknown_labels.insert(seg.state);
  for (const auto& label : unknown_labels)
    result.notes.push_back("label '" + label +
                           "' is not a state of the task: its samples are not used");
  std::vector<CircleEstimate> diametric;
  std::vector<std::vector<SegmentPoses>> parts(states.size());
  std::vector<std::size_t> index(states.size(), SIZE_MAX);
  std::vector<std::string> rejections(states.size());  // the violated bound, per state
  std::vector<StateEstimate> first(states.size());
  for (std::size_t k = 0; k < states.size(); ++k)
    if (!states[k].contacts.empty()) first[k] = state_segments(ctx, states[k], result, parts[k]);
  estimate_windows(ctx, states, options, result);
  // The states' systems are independent: solved in parallel, adopted in order.
  parallel_for(states.size(), options.threads, [&](std::size_t k) {
    if (!parts[k].empty())
      first[k].solution = solve_system(build_state_blocks(states[k], parts[k]), options.solve);
  });
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (states[k].contacts.empty() || parts[k].empty()) continue;
    adopt_first_pass(states[k], first[k], result, options, rejections[k]);
    index[k] = result.states.size();
    result.states.push_back(std::move(first[k]));
  }
  // Pass 2, repeated while it improves a parameter: a state re-estimated
  // with the others' values fixed can determine its own parameters better
  // than its first pass did (c1 pins L once h is fixed from c2), and those
  // better values then serve the states that take them.
  for (int round = 0; round < 3; ++round) {
    for (std::size_t k = 0; k < states.size(); ++k)
      if (index[k] != SIZE_MAX)
        second_pass(states[k], result.states[index[k]], parts[k], result, options);
    if (!adopt_second_pass(states, index, rejections, result, options)) break;
  }
  for (std::size_t k = 0; k < states.size(); ++k)
    if (index[k] != SIZE_MAX)
      finish_state(states[k], result.states[index[k]], parts[k], rejections[k], result, options,
                   diametric);
  fit_environment_circle(result, options, diametric);
  return result;
}

}  // namespace contactid
