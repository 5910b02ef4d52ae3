#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "contactid/parallel/ordered_sum.hpp"
#include "contactid/segment/state_rows.hpp"
#include "exact_sample.hpp"
#include "neighbour_pose.hpp"
#include "noise_moments.hpp"
#include "refine_problem.hpp"

namespace contactid::refinement {
namespace {

// Positions, among one segment's locals, of the labelled points' x and y.
std::map<std::size_t, std::pair<std::size_t, bool>> labelled_point_locals(
    const StateModel& state, const std::string& label) {
  std::map<std::size_t, std::pair<std::size_t, bool>> out;  // local -> (point, is_y)
  std::size_t local = 0, point = 0;
  for (const BoundContact& contact : state.contacts) {
    const char* own = contact.descriptor().point_label;
    const int ix = contact.constant_index("x"), iy = contact.constant_index("y");
    if (own && label == own && ix >= 0 && iy >= 0) {
      out[local + static_cast<std::size_t>(ix)] = {point, false};
      out[local + static_cast<std::size_t>(iy)] = {point, true};
      ++point;
    }
    local += contact.constant_coordinates.size();
  }
  return out;
}

const StateEstimate* estimate_of(const EstimationResult& start, const std::string& name) {
  for (const auto& e : start.states)
    if (e.state == name) return &e;
  return nullptr;
}

std::optional<std::string> out_of_bounds(const RefinementOptions& options,
                                         const std::vector<std::string>& names,
                                         const Eigen::VectorXd& x) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto b = options.bounds.find(names[i]);
    const double v = x(static_cast<Eigen::Index>(i));
    if (!std::isfinite(v) ||
        (b != options.bounds.end() && (v < b->second.first || v > b->second.second)))
      return names[i] + " = " + std::to_string(v);
  }
  return std::nullopt;
}

// F with F F^T = the covariance: Cholesky where it is definite, else from the
// eigen-decomposition (a joint model can leave a pose direction noiseless).
Eigen::Matrix<double, 6, 6> covariance_factor(const Eigen::Matrix<double, 6, 6>& covariance,
                                              std::size_t input, std::size_t sample) {
  if (!covariance.allFinite())
    throw std::invalid_argument("refine: the pose noise covariance of input " +
                                std::to_string(input) + " sample " + std::to_string(sample) +
                                " is not finite");
  const Eigen::Matrix<double, 6, 6> symmetric = 0.5 * (covariance + covariance.transpose());
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(symmetric);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(symmetric);
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

class Builder {
 public:
  Builder(const EstimationResult& start, Problem& problem) : start_(start), problem_(problem) {}

  std::size_t global(const std::string& name, double fallback) {
    if (const auto it = global_index_.find(name); it != global_index_.end()) return it->second;
    const auto p = start_.parameters.find(name);
    problem_.blocks.push_back(
        {name, p != start_.parameters.end() ? p->second.value : fallback, true});
    return global_index_[name] = problem_.blocks.size() - 1;
  }
  std::size_t nuisance(std::string name, double value) {
    problem_.blocks.push_back({std::move(name), value, false});
    return problem_.blocks.size() - 1;
  }

 private:
  const EstimationResult& start_;
  Problem& problem_;
  std::map<std::string, std::size_t> global_index_;
};

// Step of the central differences by a tilt angle: rounding costs
// ~eps |b| / h (1e-10 of the derivative), truncation ~h^2.
constexpr double kTiltStep = 1e-6;

// The rows' derivatives by a tilt angle at `pose` turned by the tilt, by
// central differences; false where a perturbed pose changes the number of
// rows (the model is undefined nearby).
bool tilt_derivative(const StateModel& state, const PoseMatrix& pose, const TiltModel& tilt,
                     std::size_t k, Eigen::Index rows, Eigen::MatrixXd& dA, Eigen::VectorXd& db) {
  auto plus = tilt.angles, minus = tilt.angles;
  plus[k] += kTiltStep;
  minus[k] -= kTiltStep;
  const PoseMatrix at_plus = tilted_pose(pose, plus, tilt.pivot);
  const PoseMatrix at_minus = tilted_pose(pose, minus, tilt.pivot);
  const StateRows up = state_rows(state, std::span<const PoseMatrix>(&at_plus, 1));
  const StateRows down = state_rows(state, std::span<const PoseMatrix>(&at_minus, 1));
  if (up.A.rows() != rows || down.A.rows() != rows) return false;
  dA = (up.A - down.A) / (2.0 * kTiltStep);
  db = (up.b - down.b) / (2.0 * kTiltStep);
  return true;
}

// Each free tilt angle's column: the rows' derivatives at the sample's
// measured pose and, for the instruments, at the neighbours' pose (both as
// measured, untilted); false where either is undefined nearby.
bool add_tilt_columns(const StateModel& state, const PoseMatrix& pose,
                      const PoseMatrix& neighbours_pose, const TiltModel& tilt,
                      const std::array<std::size_t, kTiltAngles>& blocks, Eigen::Index rows,
                      SampleRows& sample) {
  for (std::size_t k = 0; k < kTiltAngles; ++k) {
    if (!tilt.free[k]) continue;
    TiltColumn c{blocks[k], tilt.angles[k], {}, {}, {}, {}};
    if (!tilt_derivative(state, pose, tilt, k, rows, c.dA, c.db) ||
        !tilt_derivative(state, neighbours_pose, tilt, k, rows, c.dA_instrument, c.db_instrument))
      return false;
    sample.tilts.push_back(std::move(c));
  }
  return true;
}

// Why `state` cannot be refined by its exact conditions ("" when it can): a
// contact without one, or a parameter one reads with no start.
std::string exact_trouble(const StateModel& state, const EstimationResult& start,
                          const RefinementOptions& options, bool circle) {
  const std::array<std::string, 3> circle_names = {options.circle_center_x, options.circle_center_y,
                                                   options.circle_radius};
  for (const BoundContact& contact : state.contacts) {
    const PluginDescriptor& d = contact.descriptor();
    if (d.exact_residual_count == 0)
      return "contact " + contact.name + " (" + d.name + ") has no exact condition";
    for (std::uint32_t j = 0; j < d.exact_parameter_count; ++j) {
      const std::string name = d.exact_parameters[j];
      const bool from_circle =
          circle && std::find(circle_names.begin(), circle_names.end(), name) != circle_names.end();
      if (!from_circle && !start.parameters.count(name))
        return "the exact condition of contact " + contact.name + " reads " + name +
               ", which has no two-pass value";
    }
  }
  return "";
}

// Every sample of the state's segments as an ExactSample, weighted at the
// start's values; a sample where a condition is undefined nearby is left out.
void add_exact_state(const StateModel& state, const StateEstimate& est,
                     const std::vector<std::vector<PoseMatrix>>& poses,
                     const EstimationResult& start, const PoseCovarianceAt& noise,
                     const TiltModel& tilt, const std::array<std::size_t, kTiltAngles>& tilt_block,
                     double margin, bool instrumented, Builder& builder, Problem& problem) {
  ExactSample model;
  model.state = &state;
  model.instrumented = instrumented;
  for (const BoundContact& contact : state.contacts) {
    const PluginDescriptor& d = contact.descriptor();
    std::vector<std::size_t> slots;
    for (std::uint32_t j = 0; j < d.exact_parameter_count; ++j) {
      const std::size_t block = builder.global(d.exact_parameters[j], 0.0);
      auto at = std::find(model.blocks.begin(), model.blocks.end(), block);
      if (at == model.blocks.end()) at = model.blocks.insert(model.blocks.end(), block);
      slots.push_back(static_cast<std::size_t>(at - model.blocks.begin()));
    }
    model.slots.push_back(std::move(slots));
    model.residuals += static_cast<Eigen::Index>(d.exact_residual_count);
  }
  if (model.residuals > kMaxSampleRows)
    throw std::invalid_argument("refine: state " + state.name + " gives " +
                                std::to_string(model.residuals) +
                                " exact residuals per sample; at most " +
                                std::to_string(kMaxSampleRows) + " are supported");
  for (std::size_t k = 0; k < kTiltAngles; ++k)
    if (tilt.free[k]) {
      model.tilt_slot[k] = static_cast<int>(model.blocks.size());
      model.blocks.push_back(tilt_block[k]);
    }
  std::vector<double> values;
  for (std::size_t b : model.blocks) values.push_back(problem.blocks[b].value);
  for (const std::size_t index : est.segments) {
    const Segment& seg = start.segments[index];
    const auto& input = poses.at(seg.input);
    const auto [first, last] = samples_within_margin(seg, input, margin);
    problem.boundary_samples_left_out += seg.size() - (last + 1 - first);
    for (std::size_t i = first; i <= last; ++i) {
      ExactSample sample = model;
      sample.pose = input[i];
      sample.weight_pose = neighbour_pose(input, i);
      sample.factor = covariance_factor(noise(seg.input, i), seg.input, i);
      // Defined at the measured pose too, where the cost is evaluated: the
      // weights are taken at the neighbours' pose, which may cross into the
      // contact where the measured one does not (c4 near the surface).
      if (refresh_exact_weights(sample, tilt, values.data()) &&
          exact_defined(sample, tilt, values.data()))
        problem.exact.push_back(std::move(sample));
    }
  }
}

}  // namespace

std::pair<std::size_t, std::size_t> samples_within_margin(const Segment& segment,
                                                          const std::vector<PoseMatrix>& input,
                                                          double margin) {
  if (input.empty() || segment.first >= input.size()) return {1, 0};
  std::size_t first = segment.first, last = std::min(segment.last, input.size() - 1);
  if (!(margin > 0.0) || last == first) return {first, last};
  const double begin = input[first].t, end = input[last].t;
  // A nanosecond's slack, so that 0.1 s at 1 kHz is 100 samples whatever
  // the rounding of the sample times.
  const double cut = std::min(margin, 0.25 * (end - begin)) - 1e-9;
  if (segment.first > 0)
    while (first < last && input[first].t < begin + cut) ++first;
  if (segment.last + 1 < input.size())
    while (last > first && input[last].t > end - cut) --last;
  return {first, last};
}

Eigen::MatrixXd curvature_covariance(const StateModel& state, const StateColumns& columns,
                                     const PoseMatrix& pose,
                                     const Eigen::Matrix<double, 6, 6>& factor,
                                     const Eigen::VectorXd& y, std::vector<ContactRows>& scratch) {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  const NoisyFunction residual = [&](const Eigen::Matrix<double, 6, 1>& u, Eigen::VectorXd& r) {
    rows_at_pose(state, columns, moved_along(pose, factor * u), scratch, A, b);
    if (A.rows() == 0 || A.cols() != y.size()) return false;
    r = b - A * y;
    return true;
  };
  std::array<bool, 6> moves{};
  for (int k = 0; k < 6; ++k) moves[static_cast<std::size_t>(k)] = factor.col(k).norm() > 0.0;
  NoiseMoments moments;
  if (!noise_moments(residual, moves, kNoiseMomentStep, moments)) return {};
  return moments.second_order;
}

namespace {

// Sample i of `input` as rows of `state` in the segment whose unknowns are
// `y` (y_start their start values): nothing where the state has no rows
// there or the weights' pose or moments are undefined. `noise_seen` is set
// where the sample's rows are defined and its noise is not zero.
std::optional<SampleRows> sample_rows(const StateModel& state, const StateColumns& columns,
                                      const std::vector<PoseMatrix>& input, std::size_t i,
                                      std::size_t input_index, const std::vector<YEntry>& y,
                                      const Eigen::VectorXd& y_start, const PoseCovarianceAt& noise,
                                      const TiltModel& tilt,
                                      const std::array<std::size_t, kTiltAngles>& tilt_block,
                                      std::vector<ContactRows>& scratch, bool& noise_seen) {
  const PoseMatrix pose = tilted_pose(input[i], tilt.angles, tilt.pivot);
  PoseSensitiveRows rows = pose_sensitive_rows(state, pose);
  if (!rows.valid) return std::nullopt;
  const PoseMatrix neighbours = neighbour_pose(input, i);
  const PoseMatrix weight_pose = tilted_pose(neighbours, tilt.angles, tilt.pivot);
  PoseSensitiveRows at_weight_pose = pose_sensitive_rows(state, weight_pose);
  const Eigen::Matrix<double, 6, 6> factor =
      covariance_factor(tilted_covariance(noise(input_index, i), tilt.angles), input_index, i);
  const RowNoiseShift shift = pose_noise_shift(state, weight_pose, factor);
  noise_seen = !factor.isZero(0.0);
  if (!at_weight_pose.valid || !shift.valid || at_weight_pose.rows.rows() != rows.rows.rows())
    return std::nullopt;
  if (rows.rows.rows() > refinement::kMaxSampleRows)
    throw std::invalid_argument("refine: state " + state.name + " gives " +
                                std::to_string(rows.rows.rows()) + " rows per sample; at most " +
                                std::to_string(refinement::kMaxSampleRows) + " are supported");
  SampleRows sample;
  if (tilt.any_free() &&
      !add_tilt_columns(state, input[i], neighbours, tilt, tilt_block, rows.rows.rows(), sample))
    return std::nullopt;
  sample.A = rows.rows.A - shift.A;
  sample.b = rows.rows.b - shift.b;
  sample.Z = at_weight_pose.rows.A - shift.A;
  for (std::size_t j = 0; j < 6; ++j) {
    sample.dA[j] = Eigen::MatrixXd::Zero(sample.A.rows(), sample.A.cols());
    sample.db[j] = Eigen::VectorXd::Zero(sample.b.size());
    for (std::size_t k = 0; k < 6; ++k) {
      const double f = factor(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j));
      if (f == 0.0) continue;
      sample.dA[j] += f * at_weight_pose.dA[k];
      sample.db[j] += f * at_weight_pose.db[k];
    }
  }
  sample.curvature = curvature_covariance(state, columns, weight_pose, factor, y_start, scratch);
  if (sample.curvature.size() == 0) return std::nullopt;
  sample.y = y;
  return sample;
}

}  // namespace

Problem build_problem(const std::vector<StateModel>& states,
                      const std::vector<std::vector<PoseMatrix>>& poses,
                      const EstimationResult& start, const PoseCovarianceAt& noise,
                      const RefinementOptions& options, const TiltModel& tilt) {
  Problem problem;
  problem.tilt = tilt;
  Builder builder(start, problem);
  std::array<std::size_t, kTiltAngles> tilt_block{};
  for (std::size_t k = 0; k < kTiltAngles; ++k)
    if (tilt.free[k]) tilt_block[k] = builder.global(kTiltNames[k], tilt.angles[k]);
  const bool circle_named = !options.circle_center_x.empty() && !options.circle_center_y.empty() &&
                            !options.circle_radius.empty();
  problem.circle = circle_named && start.circle.has_value();
  if (circle_named && !problem.circle)
    problem.notes.push_back("no circle in the start: the " + options.point_label +
                            " points are refined as free points");
  std::size_t cx = 0, cy = 0, radius = 0;
  if (problem.circle) {
    cx = builder.global(options.circle_center_x, start.circle->center.x());
    cy = builder.global(options.circle_center_y, start.circle->center.y());
    radius = builder.global(options.circle_radius, start.circle->radius);
  }
  bool any_noise = false;
  for (const StateModel& state : states) {
    const StateEstimate* est = estimate_of(start, state.name);
    if (!est || est->segments.empty()) continue;
    // Its exact conditions read only the globals, not the state's own
    // two-pass solution, so they take part whatever that says: the rows may
    // be the wrong model (c2 under heading changes collapses to r ~ 0). A
    // state whose contacts give no rows at all (the peg's c4) has nothing
    // else, so it takes part by them whatever the setting, but not beside a
    // free tilt (not combined in this version, refinement.cpp).
    const bool rowless = state.only_exact_conditions();
    if (rowless && !options.exact_conditions && tilt.any_free()) {
      problem.notes.push_back("state " + state.name +
                              " left out: it has only exact conditions, which are not combined "
                              "with the tilts in this version");
      continue;
    }
    if (options.exact_conditions || rowless) {
      const std::string why = exact_trouble(state, start, options, problem.circle);
      if (why.empty()) {
        add_exact_state(state, *est, poses, start, noise, tilt, tilt_block, options.boundary_margin,
                        !options.exact_conditions, builder, problem);
        problem.states.push_back(state.name);
        problem.exact_states.push_back(state.name);
        continue;
      }
      problem.notes.push_back("state " + state.name + " refined by its rows: " + why);
    }
    const Solution& sol = est->solution;
    if (!sol.identifiable) {
      problem.notes.push_back("state " + state.name +
                              " left out: its two-pass estimate is not identifiable");
      continue;
    }
    const StateLayout layout = state_layout(state, est->segments.size());
    const std::vector<std::string> names = layout.names();
    if (const auto why = out_of_bounds(options, names, sol.x)) {
      problem.notes.push_back("state " + state.name + " left out: its two-pass estimate has " +
                              *why + ", outside the bounds");
      continue;
    }
    const auto points = problem.circle ? labelled_point_locals(state, options.point_label)
                                       : std::map<std::size_t, std::pair<std::size_t, bool>>{};
    std::vector<YEntry> globals;
    for (std::size_t g = 0; g < layout.globals.size(); ++g)
      globals.push_back({YEntry::Kind::direct,
                         builder.global(layout.globals[g], sol.x(static_cast<Eigen::Index>(g))), 0,
                         0});
    problem.states.push_back(state.name);
    const StateColumns columns = state_columns(state);

    for (std::size_t s = 0; s < est->segments.size(); ++s) {
      const Segment& seg = start.segments[est->segments[s]];
      const std::string prefix = state.name + "[" + std::to_string(est->segments[s]) + "].";
      std::vector<YEntry> y = globals;
      std::map<std::size_t, std::size_t> angle_of_point;
      for (std::size_t l = 0; l < layout.locals.size(); ++l) {
        const double value = sol.x(static_cast<Eigen::Index>(layout.local_column(s, l)));
        const auto p = points.find(l);
        if (p == points.end()) {
          y.push_back(
              {YEntry::Kind::direct, builder.nuisance(prefix + layout.locals[l], value), 0, 0});
          continue;
        }
        auto [point, is_y] = p->second;
        if (!angle_of_point.count(point)) {
          // The start point's direction from the start circle's centre.
          std::size_t lx = l, ly = l;
          for (const auto& [other, where] : points)
            if (where.first == point) (where.second ? ly : lx) = other;
          const double px = sol.x(static_cast<Eigen::Index>(layout.local_column(s, lx)));
          const double py = sol.x(static_cast<Eigen::Index>(layout.local_column(s, ly)));
          angle_of_point[point] = builder.nuisance(
              prefix + layout.locals[lx] + ".angle",
              std::atan2(py - start.circle->center.y(), px - start.circle->center.x()));
        }
        y.push_back({is_y ? YEntry::Kind::rim_y : YEntry::Kind::rim_x, angle_of_point[point],
                     is_y ? cy : cx, radius});
      }
      problem.segments.push_back({&state, y});
      std::vector<double> start_values;
      for (const Block& block : problem.blocks) start_values.push_back(block.value);
      const Eigen::VectorXd y_start = assemble_y(y, start_values);
      const auto& input = poses.at(seg.input);
      const auto [first, last] = samples_within_margin(seg, input, options.boundary_margin);
      problem.boundary_samples_left_out += seg.size() - (last + 1 - first);
      // Each sample's rows, weights and moments depend on its poses alone:
      // built in parallel and appended in sample order, the same for any
      // number of threads.
      struct Built {
        std::optional<SampleRows> rows;
        bool noise_seen = false;
      };
      ordered_sum<Built>(
          last >= first ? last + 1 - first : 0, options.threads,
          [&](std::size_t j) {
            Built b;
            std::vector<ContactRows> scratch;
            b.rows = sample_rows(state, columns, input, first + j, seg.input, y, y_start, noise,
                                 tilt, tilt_block, scratch, b.noise_seen);
            return b;
          },
          [&](Built& b) {
            any_noise = any_noise || b.noise_seen;
            if (b.rows) problem.samples.push_back(std::move(*b.rows));
          });
    }
  }
  for (const ExactSample& e : problem.exact) any_noise = any_noise || !e.factor.isZero(0.0);
  if ((!problem.samples.empty() || !problem.exact.empty()) && !any_noise)
    throw std::invalid_argument(
        "refine: the pose noise covariance is zero at every sample; the residuals cannot be "
        "weighted");
  if (problem.states.empty()) problem.notes.push_back("no state with segments to refine");
  return problem;
}

Eigen::VectorXd assemble_y(const std::vector<YEntry>& entries, const std::vector<double>& v) {
  Eigen::VectorXd y(static_cast<Eigen::Index>(entries.size()));
  for (std::size_t j = 0; j < entries.size(); ++j) {
    const YEntry& e = entries[j];
    const auto jj = static_cast<Eigen::Index>(j);
    switch (e.kind) {
      case YEntry::Kind::direct:
        y(jj) = v[e.block];
        break;
      case YEntry::Kind::rim_x:
        y(jj) = v[e.centre] + v[e.radius] * std::cos(v[e.block]);
        break;
      case YEntry::Kind::rim_y:
        y(jj) = v[e.centre] + v[e.radius] * std::sin(v[e.block]);
        break;
    }
  }
  return y;
}

std::vector<YPartial> y_partials(const std::vector<YEntry>& entries, const std::vector<double>& v) {
  std::vector<YPartial> out;
  for (std::size_t j = 0; j < entries.size(); ++j) {
    const YEntry& e = entries[j];
    const auto jj = static_cast<Eigen::Index>(j);
    if (e.kind == YEntry::Kind::direct) {
      out.push_back({jj, e.block, 1.0});
      continue;
    }
    const double g = v[e.block], R = v[e.radius];
    const bool is_y = e.kind == YEntry::Kind::rim_y;
    out.push_back({jj, e.centre, 1.0});
    out.push_back({jj, e.radius, is_y ? std::sin(g) : std::cos(g)});
    out.push_back({jj, e.block, is_y ? R * std::cos(g) : -R * std::sin(g)});
  }
  return out;
}

}  // namespace contactid::refinement
