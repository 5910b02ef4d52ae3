// The refinement's problem as plain data: scalar parameter blocks and, per
// sample, its closure rows with their pose derivatives and the map from the
// blocks to the state's unknown vector y. Built once from the two-pass
// result; the Ceres problem and the Cramér-Rao bound both read it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "contactid/refine/refinement.hpp"
#include "contactid/segment/state_rows.hpp"
#include "tilt_model.hpp"

namespace contactid::refinement {

/// How one entry of a state's unknown vector y comes from the blocks.
/// rim_x: x = blocks[a] + blocks[c] cos(blocks[g]); rim_y: y = blocks[b] +
/// blocks[c] sin(blocks[g]) (a, b = circle centre, c = radius, g = angle).
struct YEntry {
  enum class Kind { direct, rim_x, rim_y } kind = Kind::direct;
  std::size_t block = 0;               ///< direct: the block; rim: the angle
  std::size_t centre = 0, radius = 0;  ///< rim: the centre coordinate's and the radius' block
};

/// Rows of one sample over all of a state's contacts (c23 has 4); the
/// residual's whitening works on the stack up to this.
inline constexpr Eigen::Index kMaxSampleRows = 8;

/// A free tilt angle's block and the rows' derivatives by it at `at`, the
/// angle the rows were evaluated at: with the angle at g the rows are
/// A + (g - at) dA and b + (g - at) db (relinearised at the solution by
/// refine() until the angle stops moving).
struct TiltColumn {
  std::size_t block = 0;
  double at = 0.0;
  Eigen::MatrixXd dA;
  Eigen::VectorXd db;
  /// The same derivatives at the neighbours' pose (SampleRows::Z's): the
  /// instruments' column for the angle, db_Z - dA_Z y, shares no noise with
  /// the sample as Z does not.
  Eigen::MatrixXd dA_instrument;
  Eigen::VectorXd db_instrument;
};

/// One sample's rows. dA[k], db[k] are the derivatives along column k of a
/// factor F of the pose noise's covariance (F F^T), so the residual's
/// covariance is sum_k d_k d_k^T with d_k = db[k] - dA[k] y.
struct SampleRows {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  std::array<Eigen::MatrixXd, 6> dA;
  std::array<Eigen::VectorXd, 6> db;
  std::vector<YEntry> y;          ///< one per column of A
  std::vector<TiltColumn> tilts;  ///< the free tilt angles (none for the rigid model)
  /// The instruments: A at the neighbours' pose (as the weights), which
  /// shares no noise with this sample (instrumented_solve.hpp).
  Eigen::MatrixXd Z;
  /// What the rows' curvature in the pose adds to the residual's covariance
  /// (noise_moments.hpp), at the weights' pose and the start's y; held there
  /// (it is second order, and y moves by far less than its scale). Empty
  /// where not computed.
  Eigen::MatrixXd curvature;
};

/// One sample's exact conditions (ContactModel::exact_residual) over every
/// contact of its state: nonlinear in the global blocks they read, with no
/// per-segment constants. The residuals' covariance and mean under the pose
/// noise are held between solves (refresh_exact_weights, exact_sample.hpp).
struct ExactSample {
  const StateModel* state = nullptr;
  PoseMatrix pose;         ///< as measured, in W (the tilt is applied when evaluating)
  PoseMatrix weight_pose;  ///< predicted from the neighbours alone, for the weights
  Eigen::Matrix<double, 6, 6> factor =
      Eigen::Matrix<double, 6, 6>::Zero();  ///< F with F F^T the pose noise covariance (W)
  std::vector<std::size_t> blocks;          ///< the global blocks read, each once
  /// Per contact: the positions in `blocks` of its exact parameters, in its order.
  std::vector<std::vector<std::size_t>> slots;
  /// Position in `blocks` of each free tilt angle; -1 where the angle is held.
  std::array<int, kTiltAngles> tilt_slot{-1, -1, -1, -1};
  Eigen::Index residuals = 0;
  Eigen::MatrixXd whitening;  ///< L^-1, with L L^T the residuals' covariance
  Eigen::VectorXd shift;      ///< the residuals' mean under the noise (second order)
  /// Left out after a solve at whose solution its condition is undefined
  /// (the peg's c4 where the tip rim barely crosses the surface plane):
  /// whitened_exact then fails and the Ceres cost gives zeros.
  bool retired = false;
  /// Takes part in the instrumented solve (its Jacobian at weight_pose the
  /// instrument): the samples of a state that has no rows, refined beside
  /// the rows. With `exact_conditions` every exact state stays least squares:
  /// from one heading the instruments were weak (docs/accuracy.md).
  bool instrumented = false;
};

struct Block {
  std::string name;  ///< a global's name, or "<state>[<segment>].<local>", or "...angle"
  double value = 0.0;
  bool global = false;  ///< a task parameter (reported), not a nuisance
};

/// One segment of one state: how its unknown vector comes from the blocks
/// (for the derived quantities of its contacts).
struct SegmentMap {
  const StateModel* state = nullptr;
  std::vector<YEntry> y;
};

struct Problem {
  std::vector<Block> blocks;
  std::vector<SampleRows> samples;
  std::vector<ExactSample> exact;  ///< the samples of the states refined by their exact conditions
  TiltModel tilt;                  ///< the held angles and pivot the exact samples are turned by
  std::vector<SegmentMap> segments;
  std::vector<std::string> states;
  std::vector<std::string> exact_states;  ///< those of `states` with ExactSamples
  std::vector<std::string> notes;
  bool circle = false;  ///< the labelled points lie on the circle
  /// Samples of the segments taken part left out by the boundary margin.
  std::size_t boundary_samples_left_out = 0;
};

/// The first and last sample of `segment` that the refinement uses: all of
/// it, less `margin` seconds at each end where another segment of the same
/// input meets it, and at most a quarter of its duration per end. An empty
/// range (first > last) for a segment outside the input.
std::pair<std::size_t, std::size_t> samples_within_margin(const Segment& segment,
                                                          const std::vector<PoseMatrix>& input,
                                                          double margin);

/// What the rows' curvature in the pose adds to the covariance of b - A y
/// at `pose` under the pose noise F F^T (noise_moments.hpp: the second-order
/// part), with `columns` = state_columns(state) and `scratch` the caller's;
/// empty where the rows are undefined within a step.
Eigen::MatrixXd curvature_covariance(const StateModel& state, const StateColumns& columns,
                                     const PoseMatrix& pose,
                                     const Eigen::Matrix<double, 6, 6>& factor,
                                     const Eigen::VectorXd& y, std::vector<ContactRows>& scratch);

/// Builds the problem; empty `samples` and `exact` mean nothing to refine
/// (notes say why). The rows are those of the poses turned by `tilt` (tilt_model.hpp);
/// each free angle is a global block starting at its `angles` value.
Problem build_problem(const std::vector<StateModel>& states,
                      const std::vector<std::vector<PoseMatrix>>& poses,
                      const EstimationResult& start, const PoseCovarianceAt& noise,
                      const RefinementOptions& options, const TiltModel& tilt = {});

/// y of a sample (or segment) from block values, and dy/d(blocks) as
/// (entry of y, block, value).
Eigen::VectorXd assemble_y(const std::vector<YEntry>& y, const std::vector<double>& values);
struct YPartial {
  Eigen::Index entry;
  std::size_t block;
  double value;
};
std::vector<YPartial> y_partials(const std::vector<YEntry>& y, const std::vector<double>& values);

}  // namespace contactid::refinement
