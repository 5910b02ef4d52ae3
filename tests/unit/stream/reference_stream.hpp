// The streaming path as it was before the per-sample latency work (issue 5),
// kept as an oracle for the fast path: one pose's rows and their derivatives
// through seven build_state_system calls per state, a fresh from-scratch
// window::fit_window (with its SVD) for every fit, every state's contacts
// evaluated on their own, the estimates recomputed on every call. Only the
// code that was replaced is copied here; the pieces that were kept (the
// moving windows, the forward filter, the information factors) are used as
// they are.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contactid/estimate/labelled_estimation.hpp"
#include "contactid/segment/fixed_prior.hpp"
#include "contactid/segment/state_scores.hpp"
#include "contactid/stream/causal_scorer.hpp"
#include "contactid/stream/forward_filter.hpp"
#include "contactid/stream/state_information.hpp"
#include "contactid/stream/stream_engine.hpp"
#include "contactid/window/sliding_window.hpp"
#include "contactid/window/window_fit.hpp"

namespace contactid::reference {

inline LinearSystem rows_at(const StateModel& state, const PoseMatrix& pose) {
  const SegmentPoses one{std::span<const PoseMatrix>(&pose, 1), 0};
  return build_state_system(state, std::span<const SegmentPoses>(&one, 1));
}

inline PoseMatrix perturbed(const PoseMatrix& pose, int axis, bool rotate, double step) {
  PoseMatrix out = pose;
  if (!rotate) {
    out.position[static_cast<std::size_t>(axis)] += step;
    return out;
  }
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(step, Eigen::Vector3d::Unit(axis)).toRotationMatrix() * pose.R();
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out.rotation.data()) = R;
  return out;
}

inline PoseSensitiveRows pose_sensitive_rows(const StateModel& state, const PoseMatrix& pose) {
  PoseSensitiveRows out;
  out.rows = rows_at(state, pose);
  if (out.rows.rows() == 0) return out;
  for (int k = 0; k < 6; ++k) {
    const bool rotate = k >= 3;
    const double step = 1e-7;
    const LinearSystem moved = rows_at(state, perturbed(pose, k % 3, rotate, step));
    if (moved.rows() != out.rows.rows()) return out;
    out.dA[static_cast<std::size_t>(k)] = (moved.A - out.rows.A) / step;
    out.db[static_cast<std::size_t>(k)] = (moved.b - out.rows.b) / step;
  }
  out.valid = true;
  return out;
}

inline Eigen::MatrixXd residual_covariance(const StateModel& state, const PoseMatrix& pose,
                                           const Eigen::VectorXd& y, const PoseNoise& noise,
                                           Eigen::Index rows) {
  const PoseSensitiveRows sens = reference::pose_sensitive_rows(state, pose);
  if (!sens.valid || sens.rows.rows() != rows) return {};
  Eigen::MatrixXd J(rows, 6);
  for (std::size_t k = 0; k < 6; ++k)
    J.col(static_cast<Eigen::Index>(k)) = sens.db[k] - sens.dA[k] * y;
  Eigen::Matrix<double, 6, 1> variances;
  variances.head<3>().setConstant(noise.position_std * noise.position_std);
  variances.tail<3>().setConstant(noise.orientation_std * noise.orientation_std);
  return J * variances.asDiagonal() * J.transpose();
}

inline Eigen::MatrixXd columns_of(const Eigen::MatrixXd& A, const std::vector<Eigen::Index>& cols) {
  Eigen::MatrixXd out(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t j = 0; j < cols.size(); ++j)
    out.col(static_cast<Eigen::Index>(j)) = A.col(cols[j]);
  return out;
}

/// stream::CausalStateScorer before the fast path (default lengths only).
class Scorer {
 public:
  Scorer(const StateModel& state, const FixedValues& fixed, const PoseNoise& noise,
         const ScoreSettings& settings)
      : state_(state), noise_(noise), settings_(settings), unweighted_(1, 1) {
    const StateLayout layout = state_layout(state, 1);
    unknowns_ = layout.names();
    globals_ = layout.globals.size();
    for (const auto& c : state.contacts)
      expected_rows_ += static_cast<std::size_t>(c.rows_per_sample());
    held_ = split_fixed(unknowns_, fixed, globals_);
    const auto nfree = static_cast<Eigen::Index>(held_.free.size());
    const Eigen::Index scored = nfree + held_.prior.rows();
    prior_factor_ = window::RowFactor(scored);
    if (held_.prior.rows() > 0)
      prior_factor_.add_rows(held_.prior, Eigen::VectorXd::Zero(held_.prior.rows()), {});
    unweighted_ = window::SlidingWindowQR(nfree, settings.window, false);
    std::vector<std::size_t> lengths;
    for (std::size_t divisor : {1, 2, 4})
      if (const std::size_t L = settings.window / divisor;
          L >= 3 && std::find(lengths.begin(), lengths.end(), L) == lengths.end())
        lengths.push_back(L);
    if (lengths.empty()) lengths.push_back(std::max<std::size_t>(settings.window, 1));
    for (std::size_t L : lengths) whitened_.emplace_back(scored, L, false);
  }

  stream::CausalScore push(const PoseMatrix& pose) {
    const double log_kappa = std::log(settings_.outlier_scale);
    const double shrink = 1.0 - 1.0 / (settings_.outlier_scale * settings_.outlier_scale);
    const double worst_sample =
        static_cast<double>(expected_rows_) * (log_kappa - 0.5 * shrink * settings_.residual_cap);
    const LinearSystem sys = rows_at(state_, pose);
    const Eigen::Index m = sys.rows();
    const Eigen::MatrixXd A_free = columns_of(sys.A, held_.free);
    const Eigen::MatrixXd A_fixed = columns_of(sys.A, held_.fixed);
    const Eigen::VectorXd b = sys.b - A_fixed * held_.fixed_values;
    unweighted_.push(A_free, b, {});
    Eigen::VectorXd y(static_cast<Eigen::Index>(unknowns_.size()));
    {
      const window::WindowFit ref = window::fit_window(unweighted_.current());
      for (std::size_t j = 0; j < held_.fixed.size(); ++j)
        y(held_.fixed[j]) = held_.fixed_values(static_cast<Eigen::Index>(j));
      for (std::size_t j = 0; j < held_.free.size(); ++j)
        y(held_.free[j]) = ref.x.size() ? ref.x(static_cast<Eigen::Index>(j)) : 0.0;
    }
    stream::CausalScore out;
    Aw_.resize(0, static_cast<Eigen::Index>(unknowns_.size()));
    bw_.resize(0);
    Eigen::MatrixXd A_scored(0, prior_factor_.unknowns());
    Eigen::VectorXd b_scored(0);
    if (m > 0) {
      const Eigen::MatrixXd C = reference::residual_covariance(state_, pose, y, noise_, m);
      Eigen::LLT<Eigen::MatrixXd> llt;
      if (C.size() > 0) llt.compute(C);
      if (C.size() > 0 && llt.info() == Eigen::Success && C.diagonal().minCoeff() > 0.0) {
        Aw_ = llt.matrixL().solve(sys.A);
        bw_ = llt.matrixL().solve(sys.b);
        out.usable = Aw_.allFinite() && bw_.allFinite();
      }
    }
    if (out.usable) {
      const Eigen::MatrixXd Aw_fixed = columns_of(Aw_, held_.fixed);
      A_scored.resize(m, static_cast<Eigen::Index>(held_.free.size()) + held_.prior.rows());
      A_scored.leftCols(static_cast<Eigen::Index>(held_.free.size())) = columns_of(Aw_, held_.free);
      if (held_.prior.rows() > 0) A_scored.rightCols(held_.prior.rows()) = Aw_fixed;
      b_scored = bw_ - Aw_fixed * held_.fixed_values;
    } else {
      Aw_.resize(0, static_cast<Eigen::Index>(unknowns_.size()));
      bw_.resize(0);
    }
    for (auto& w : whitened_) w.push(A_scored, b_scored, {});
    if (!out.usable) {
      out.score = worst_sample;
      return out;
    }
    window::WindowFit fit;
    double best_per_dof = std::numeric_limits<double>::infinity(), used = 0.0, dof = 0.0;
    for (auto& w : whitened_) {
      const window::RowFactor* factor = &w.current();
      if (held_.prior.rows() > 0) {
        with_prior_ = *factor;
        with_prior_.merge(prior_factor_);
        factor = &with_prior_;
      }
      window::WindowFit f = window::fit_window(*factor);
      const double u = static_cast<double>(factor->rows());
      const double d = u - static_cast<double>(f.rank);
      if (!(d > 0.0) || !(f.chi2 / d < best_per_dof)) continue;
      best_per_dof = f.chi2 / d;
      fit = std::move(f);
      used = u;
      dof = d;
    }
    if (!std::isfinite(best_per_dof)) {
      out.score = worst_sample;
      return out;
    }
    const double inflation = used / dof;
    const Eigen::VectorXd e =
        fit.x.size() ? Eigen::VectorXd(b_scored - A_scored * fit.x) : b_scored;
    out.within_cap = true;
    for (Eigen::Index r = 0; r < m; ++r) {
      const double e2 = e(r) * e(r) * inflation;
      out.within_cap = out.within_cap && e2 < settings_.residual_cap;
      out.score += log_kappa - 0.5 * shrink * std::min(e2, settings_.residual_cap);
    }
    return out;
  }

  const Eigen::MatrixXd& whitened_A() const { return Aw_; }
  const Eigen::VectorXd& whitened_b() const { return bw_; }

 private:
  const StateModel& state_;
  PoseNoise noise_;
  ScoreSettings settings_;
  std::vector<std::string> unknowns_;
  std::size_t globals_ = 0;
  FixedSplit held_;
  window::RowFactor prior_factor_;
  std::size_t expected_rows_ = 0;
  window::SlidingWindowQR unweighted_;
  std::vector<window::SlidingWindowQR> whitened_;
  window::RowFactor with_prior_;
  Eigen::MatrixXd Aw_;
  Eigen::VectorXd bw_;
};

/// stream::StreamEngine's steps 1-3 before the fast path, for a setup with
/// the noise given (no warm-up), and its estimates() recomputed every call.
class Engine {
 public:
  explicit Engine(const stream::StreamSetup& setup) : setup_(setup), filter_(setup_.network) {
    const std::size_t S = setup_.states.size();
    setup_.fixed.resize(S);
    scorers_.resize(S);
    scores_.assign(S, 0.0);
    within_cap_.assign(S, 0);
    for (std::size_t s = 0; s < S; ++s) {
      globals_.push_back(setup_.states[s].global_parameters());
      std::map<std::size_t, std::pair<double, double>> prior;
      const FixedValues& f = setup_.fixed[s];
      for (std::size_t j = 0; j < globals_[s].size(); ++j) {
        const auto v = f.values.find(globals_[s][j]);
        const auto row = f.covariance.find(globals_[s][j]);
        if (v == f.values.end() || row == f.covariance.end()) continue;
        const auto c = row->second.find(globals_[s][j]);
        if (c != row->second.end() && c->second > 0.0) prior[j] = {v->second, std::sqrt(c->second)};
      }
      information_.emplace_back(globals_[s].size(), setup_.states[s].local_unknowns().size(),
                                prior);
      if (!setup_.states[s].contacts.empty())
        scorers_[s].emplace(setup_.states[s], setup_.fixed[s], *setup_.noise, setup_.scores);
    }
  }

  std::size_t push(const PoseMatrix& pose) {
    for (std::size_t s = 0; s < scorers_.size(); ++s) {
      if (!scorers_[s]) continue;
      const stream::CausalScore c = scorers_[s]->push(pose);
      scores_[s] = c.score;
      within_cap_[s] = c.within_cap;
    }
    filter_.push(scores_);
    const std::size_t state = filter_.most_likely();
    if (decided_ && *decided_ != state) information_[*decided_].close_segment();
    decided_ = state;
    if (scorers_[state] && within_cap_[state])
      information_[state].add(scorers_[state]->whitened_A(), scorers_[state]->whitened_b());
    return state;
  }

  const std::vector<double>& posterior() const { return filter_.posterior(); }
  const std::vector<double>& scores() const { return scores_; }

  std::map<std::string, stream::ParameterEstimate> estimates() const {
    std::map<std::string, stream::ParameterEstimate> out;
    for (std::size_t s = 0; s < setup_.states.size(); ++s) {
      if (setup_.states[s].contacts.empty()) continue;
      stream::GlobalEstimate e = information_[s].estimate();
      if (e.identifiable)
        for (std::size_t j = 0; j < globals_[s].size(); ++j)
          e.within_bounds = e.within_bounds && within_bounds(setup_.estimation, globals_[s][j],
                                                             e.value(static_cast<Eigen::Index>(j)));
      if (!e.identifiable || !e.within_bounds) continue;
      for (std::size_t j = 0; j < globals_[s].size(); ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        if (!(e.std(jj) <= setup_.max_std)) continue;
        const auto it = out.find(globals_[s][j]);
        if (it == out.end() || e.std(jj) < it->second.std)
          out[globals_[s][j]] = {e.value(jj), e.std(jj), setup_.states[s].name};
      }
    }
    return out;
  }

 private:
  stream::StreamSetup setup_;
  std::vector<std::optional<Scorer>> scorers_;
  std::vector<stream::StateInformation> information_;
  std::vector<std::vector<std::string>> globals_;
  stream::ForwardFilter filter_;
  std::vector<double> scores_;
  std::vector<unsigned char> within_cap_;
  std::optional<std::size_t> decided_;
};

}  // namespace contactid::reference
