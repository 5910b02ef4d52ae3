// The serial chain of a robot between two links of its URDF, with forward
// kinematics, the geometric Jacobian and inverse kinematics (orocos-kdl through
// kdl_parser; urdfdom reads and checks the file).
//
// Contract of load_kinematic_chain:
// * The file must parse as URDF (urdfdom); its reason is kept in the message.
// * base and tool must be links of the model (the message lists the links).
// * base must be an ancestor of tool: the chain runs from parent to child, so
//   that every joint's value turns the child relative to the parent exactly as
//   the URDF says. Links in other branches, or a tool above the base, are
//   refused, naming the path from the tool up to the root.
// * Every joint of the chain is revolute, continuous, prismatic or fixed, and
//   none is a mimic joint (its value would not come from its own column). At
//   least one joint moves.
// Every violation throws ConfigError(urdf file, line, reason); line is that of
// the offending <joint> element when there is one, otherwise 0.
//
// Frames: forward() gives T_base_G, the pose of G in the base link, where G is
// the tool link moved by the fixed tool offset (identity unless set). Joint
// values are in the URDF's units (rad for revolute and continuous joints, m for
// prismatic), in chain order from base to tool.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace contactid::robot {

enum class JointKind { revolute, continuous, prismatic };

struct JointInfo {
  std::string name;
  JointKind kind = JointKind::revolute;
  bool has_limits = false;  ///< false for continuous joints
  double lower = 0.0;
  double upper = 0.0;
  std::size_t line = 0;  ///< of its <joint> element in the URDF, 0 if unknown
};

using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class KinematicChain {
 public:
  KinematicChain(KinematicChain&&) noexcept;
  KinematicChain& operator=(KinematicChain&&) noexcept;
  ~KinematicChain();

  const std::string& source() const;  ///< the URDF's path, for messages
  const std::string& base() const;
  const std::string& tool() const;
  /// The chain's moving joints, base to tool.
  const std::vector<JointInfo>& joints() const;
  std::vector<std::string> joint_names() const;
  std::size_t dof() const { return joints().size(); }

  /// T_tool_G: the pose of the frame the pipeline calls G in the tool link.
  void set_tool_offset(const Eigen::Isometry3d& tool_to_g);
  const Eigen::Isometry3d& tool_offset() const;

  /// T_base_G at joint values q (size dof()).
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;

  /// The geometric Jacobian at G's origin, expressed in the base frame: rows
  /// 0-2 the linear velocity of G's origin, rows 3-5 the angular velocity.
  Jacobian jacobian(const Eigen::VectorXd& q) const;

  /// Joint values that put G at `target` (T_base_G), found by KDL's
  /// Levenberg-Marquardt solver started from `seed` and polished by Newton
  /// steps on the Jacobian; nullopt when the residual stays above
  /// `tolerance` (m, and rad for the rotation).
  std::optional<Eigen::VectorXd> inverse(const Eigen::Isometry3d& target,
                                         const Eigen::VectorXd& seed,
                                         double tolerance = 1e-12) const;

 private:
  struct Impl;
  explicit KinematicChain(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  friend KinematicChain load_kinematic_chain(const std::filesystem::path&, const std::string&,
                                             const std::string&);
};

/// Reads `urdf`, checks it (see above) and extracts the chain base -> tool.
/// \throw ConfigError naming the file, the line where one applies, and why.
KinematicChain load_kinematic_chain(const std::filesystem::path& urdf, const std::string& base,
                                    const std::string& tool);

}  // namespace contactid::robot
