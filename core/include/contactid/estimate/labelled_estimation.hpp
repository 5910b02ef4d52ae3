// Estimation on segmented data (paper section 4.4, Figs. 6 and 7): every
// state's unknowns over all of its segments at once (global parameters
// shared, window constants per segment), the same per moving window, the
// environment points (rim points) of each segment, and a circle through them.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/estimate/segments.hpp"
#include "contactid/solve/solve.hpp"

namespace contactid {

struct EstimationOptions {
  SolveOptions solve;         ///< for the whole-interval estimates
  SolveOptions window_solve;  ///< for the per-window estimates
  std::size_t window = 30;    ///< samples; 0 disables per-window estimates
  std::size_t window_stride = 1;
  std::string point_label = "rim";
  /// Names the circle-fit results are stored under; empty = no circle fit.
  std::string circle_center_x, circle_center_y, circle_radius;
  /// Plausibility limits [min, max] by parameter name: a state whose first
  /// pass puts a parameter outside them gives no parameter at all (it is
  /// evidently not the contact it claims), and a derived value outside them
  /// is not used; each case is a note.
  std::map<std::string, std::pair<double, double>> bounds;
  /// Threads for the states' first passes and the per-window estimates
  /// (parallel_for: 0 = every core); the result is the same for any number.
  unsigned threads = 1;
};

/// True when `value` is finite and within the bounds of `name` (if it has any).
bool within_bounds(const EstimationOptions& options, const std::string& name, double value);

/// A quantity computed from a state's unknowns by its contact model (e.g.
/// peg_radius = hypot(u, v)), with the std propagated to first order.
struct DerivedEstimate {
  std::string name;
  std::string contact;
  std::size_t segment = 0;  ///< index into StateEstimate::segments
  double value = 0.0;
  double std = 0.0;
};

struct StateEstimate {
  std::string state;
  std::vector<std::size_t> segments;  ///< indices into EstimationResult::segments
  Solution first_pass;                ///< from the state's own segments alone
  /// Final: pass 2 with `fixed` taken from the states that determine them
  /// best (covariance includes their uncertainty); first_pass when none.
  Solution solution;
  std::vector<std::string> fixed;
  std::vector<DerivedEstimate> derived;
};

struct EnvironmentPoint {
  std::string state;
  std::string contact;
  std::size_t segment = 0;  ///< index into EstimationResult::segments
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  /// Error model for combining points: dp = sum_g sensitivity[g] dg + e, with
  /// dg the errors of the global parameters (shared by all points, so the
  /// points' errors are correlated) and e independent, of covariance
  /// conditional_covariance (the point's covariance were the globals exact).
  std::map<std::string, Eigen::Vector2d> sensitivity;
  Eigen::Matrix2d conditional_covariance = Eigen::Matrix2d::Zero();
};

struct WindowEstimate {
  std::string state;
  std::size_t segment = 0;
  double t_center = 0.0;
  bool identifiable = false;
  double r2 = 0.0;
  double condition_number = 0.0;
  std::vector<std::string> unknowns;
  Eigen::VectorXd value;
  Eigen::VectorXd std;
};

struct ParameterEstimate {
  double value = 0.0;
  double std = 0.0;
  std::string source;  ///< the state (or "circle_fit") it was taken from
  int pass = 1;        ///< 1: the source's first pass; 2: its second pass
};

struct CircleEstimate {
  std::string method;  ///< "circle_fit" or "diametric"
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< (cx, cy, R)
  double rms = 0.0;
  std::size_t points = 0;
};

struct EstimationResult {
  std::vector<Segment> segments;
  std::vector<StateEstimate> states;
  std::map<std::string, ParameterEstimate> parameters;
  std::vector<EnvironmentPoint> points;
  std::optional<CircleEstimate> circle;
  std::vector<WindowEstimate> windows;
  std::vector<std::string> notes;  ///< what could not be estimated, and why
};

/// Estimates every state in `states` that has segments; `segments` refer to
/// `poses[input]`. Two passes (paper section 4.4): each global parameter is
/// taken from the state that determines it with the smallest standard
/// deviation (the paper's "best conditioned" rule made quantitative); then
/// every state is re-estimated with the parameters it does not determine best
/// fixed at those values, which gives its window constants (rim points).
EstimationResult estimate_segments(const std::vector<StateModel>& states,
                                   const std::vector<std::vector<PoseMatrix>>& poses,
                                   std::vector<Segment> segments, const EstimationOptions& options);

}  // namespace contactid
