// Shared by the tests that run the project's own plugins: the registry over
// the build tree's plugin folder, states bound from plugin names, and the
// simulator's samples of one phase as poses.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "contactid/closure/state_system.hpp"
#include "contactid/registry.hpp"
#include "contactid/sim/peg_kinematics.hpp"
#include "contactid/sim/simulate.hpp"
#include "contactid/task/task_config.hpp"

namespace contactid::test {

inline const Registry& plugins() {
  static const Registry registry = Registry::with_search_path({CONTACTID_PLUGIN_DIR});
  return registry;
}

inline BoundContact bind(const std::string& name, const std::string& model,
                         const std::string& motion) {
  return bind_contact(name, plugins().create_contact_model(model),
                      plugins().create_motion_constraint(motion));
}

/// {contact name, model, motion} triples.
inline StateModel state(std::string name,
                        const std::vector<std::tuple<std::string, std::string, std::string>>& cs) {
  StateModel s{std::move(name), {}};
  for (const auto& [n, m, mo] : cs) s.contacts.push_back(bind(n, m, mo));
  return s;
}

/// examples/peg_in_hole/task.yaml, read once.
inline const TaskConfig& example_task() {
  static const TaskConfig task =
      load_task_config(std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml");
  return task;
}

/// examples/peg_in_hole/task.yaml with contact c4 (c4_exact, the tip rim on
/// the hole rim) and its state added, entered from and left to free: the
/// task for the simulator's c4 probes (SimConfig::c4_duration).
inline TaskConfig task_with_c4() {
  std::ifstream in(std::string(CONTACTID_SOURCE_DIR) + "/examples/peg_in_hole/task.yaml");
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = yaml.find(from);
    if (at == std::string::npos)
      throw std::logic_error("task_with_c4: the example task has no \"" + from + "\"");
    yaml.replace(at, from.size(), to);
  };
  replace("plugins: [c1_tangent,", "plugins: [c4_exact, c1_tangent,");
  replace("contacts:", "contacts:\n  c4: {model: c4_exact, motion: fixed_in_object}");
  replace("  c23: [c2, c3]\n", "  c23: [c2, c3]\n  c4: [c4]\n");
  replace("  free: [c1]\n", "  free: [c1, c4]\n  c4: [free]\n");
  return parse_task_config(yaml, "task.yaml with c4");
}

/// Every state of `task`, its contacts bound to the plugins the task names.
inline std::vector<StateModel> task_states(const TaskConfig& task) {
  std::vector<StateModel> states;
  for (const auto& s : task.states) {
    StateModel m{s.name, {}};
    for (const auto& c : s.contacts) {
      const ContactSpec* spec = task.find_contact(c);
      m.contacts.push_back(bind(c, spec->model, spec->motion));
    }
    states.push_back(std::move(m));
  }
  return states;
}

inline StateModel c1_tangent() { return state("c1", {{"c1", "c1_tangent", "fixed_in_object"}}); }
inline StateModel c2_tangent() { return state("c2", {{"c2", "c2_tangent", "pivot_on_edge"}}); }
inline StateModel c3_tangent() { return state("c3", {{"c3", "c3_tangent", "slide_along_axis"}}); }
inline StateModel c23_tangent() {
  return state("c23",
               {{"c2", "c2_tangent", "pivot_on_edge"}, {"c3", "c3_tangent", "slide_along_axis"}});
}

/// Poses of the samples of every simulated phase labelled `label`.
inline std::vector<std::vector<PoseMatrix>> phase_poses(const Trajectory& trajectory,
                                                        const sim::SimResult& sim,
                                                        const std::string& label) {
  std::vector<std::vector<PoseMatrix>> out;
  for (const auto& seg : sim.truth.segments) {
    if (seg.state != label) continue;
    std::vector<PoseMatrix> poses;
    for (std::size_t i = seg.first_index; i <= seg.last_index; ++i)
      poses.push_back(to_matrix(trajectory.samples[i]));
    out.push_back(std::move(poses));
  }
  return out;
}

// c4 poses built independently of the plugin: the peg turned by (psi,
// theta), its tip rim point at angle `a` (in M) placed on the hole rim point
// at angle `gamma`.
inline PoseMatrix tip_rim_on_rim(const sim::SimConfig& c, double psi, double theta, double a,
                                 double gamma) {
  const Eigen::Matrix3d R = sim::peg_orientation(psi, theta, 0.0);
  const Eigen::Vector3d Q(c.hole_center_x + c.hole_radius * std::cos(gamma),
                          c.hole_center_y + c.hole_radius * std::sin(gamma), c.surface_height);
  const Eigen::Vector3d q_g(c.peg_radius * std::cos(a), c.peg_radius * std::sin(a), c.peg_length);
  PoseMatrix pose;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(pose.rotation.data()) = R;
  Eigen::Map<Eigen::Vector3d>(pose.position.data()) = Q - R * q_g;
  return pose;
}

// The oracle: the tip rim's crossings of z = h by sign changes on a dense
// grid and bisection, and the largest distance of one from the hole axis.
inline double farthest_crossing(const sim::SimConfig& c, const PoseMatrix& pose) {
  const Eigen::Matrix3d R = pose.R();
  const Eigen::Vector3d p(pose.position[0], pose.position[1], pose.position[2]);
  const auto point = [&](double a) {
    return Eigen::Vector3d(p + R * Eigen::Vector3d(c.peg_radius * std::cos(a),
                                                   c.peg_radius * std::sin(a), c.peg_length));
  };
  const auto height = [&](double a) { return point(a).z() - c.surface_height; };
  double farthest = -1.0;
  constexpr int kSteps = 4096;
  for (int i = 0; i < kSteps; ++i) {
    double lo = 2.0 * M_PI * i / kSteps, hi = 2.0 * M_PI * (i + 1) / kSteps;
    if ((height(lo) < 0) == (height(hi) < 0)) continue;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      ((height(mid) < 0) == (height(lo) < 0) ? lo : hi) = mid;
    }
    const Eigen::Vector3d x = point(0.5 * (lo + hi));
    farthest = std::max(farthest, std::hypot(x.x() - c.hole_center_x, x.y() - c.hole_center_y));
  }
  return farthest;
}

inline double truth(const sim::SimResult& sim, const std::string& name) {
  for (const auto& [n, v] : sim.truth.parameters)
    if (n == name) return v;
  throw std::out_of_range(name);
}

}  // namespace contactid::test
