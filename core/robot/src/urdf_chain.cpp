// load_kinematic_chain: URDF file -> checked KinematicChain (rules in
// kinematic_chain.hpp). urdfdom parses and checks the XML and the tree;
// kdl_parser turns the model into a KDL tree, from which the chain is cut.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <fstream>
#include <kdl_parser/kdl_parser.hpp>
#include <regex>
#include <sstream>

#include "chain_impl.hpp"
#include "contactid/errors.hpp"

namespace contactid::robot {
namespace {

// urdfdom reports why a file is refused through console_bridge only; this
// handler keeps the errors so that they reach the exception's message.
class CollectErrors final : public console_bridge::OutputHandler {
 public:
  std::string errors;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    errors += (errors.empty() ? "" : "; ") + text;
  }
};

std::string read_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path.string(), 0, "is a directory, not a URDF file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string(), 0, "cannot open the URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// 1-based line of the element <tag ... name="NAME">, 0 when not found.
std::size_t element_line(const std::string& text, const std::string& tag, const std::string& name) {
  std::string quoted;
  for (char c : name) {
    if (std::string_view("\\^$.|?*+()[]{}").find(c) != std::string_view::npos) quoted += '\\';
    quoted += c;
  }
  const std::regex pattern("<" + tag + "\\b[^>]*\\bname\\s*=\\s*[\"']" + quoted + "[\"']");
  std::smatch match;
  if (!std::regex_search(text, match, pattern)) return 0;
  const auto begin = text.begin();
  return 1 + static_cast<std::size_t>(std::count(begin, begin + match.position(0), '\n'));
}

std::string link_list(const urdf::ModelInterface& model) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::vector<std::string> names;
  for (const auto& link : links) names.push_back(link->name);
  std::sort(names.begin(), names.end());
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

urdf::ModelInterfaceSharedPtr parse_model(const std::string& text, const std::string& source) {
  CollectErrors handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw ConfigError(
        source, 0,
        "not a valid URDF" + (handler.errors.empty() ? std::string() : ": " + handler.errors));
  return model;
}

/// The joints from base down to tool, in that order, checked.
std::vector<urdf::JointConstSharedPtr> chain_joints(const urdf::ModelInterface& model,
                                                    const std::string& text,
                                                    const std::string& source,
                                                    const std::string& base,
                                                    const std::string& tool) {
  for (const auto& [role, name] : {std::pair{"base", base}, std::pair{"tool", tool}})
    if (!model.getLink(name))
      throw ConfigError(source, 0,
                        std::string(role) + " link '" + name +
                            "' is not in the URDF (links: " + link_list(model) + ")");
  if (base == tool) throw ConfigError(source, 0, "base and tool are the same link '" + base + "'");

  std::vector<urdf::JointConstSharedPtr> joints;
  std::string path = tool;
  urdf::LinkConstSharedPtr link = model.getLink(tool);
  while (link && link->name != base) {
    if (!link->parent_joint) break;  // the root
    joints.push_back(link->parent_joint);
    link = link->getParent();
    path += " -> " + link->name;
  }
  if (!link || link->name != base)
    throw ConfigError(source, 0,
                      "no chain from base '" + base + "' down to tool '" + tool + "': '" + base +
                          "' is not an ancestor of '" + tool + "' (from the tool up: " + path +
                          "); the base must be above the tool in the URDF tree");
  std::reverse(joints.begin(), joints.end());

  for (const auto& joint : joints) {
    const std::size_t line = element_line(text, "joint", joint->name);
    if (joint->type == urdf::Joint::FLOATING || joint->type == urdf::Joint::PLANAR ||
        joint->type == urdf::Joint::UNKNOWN)
      throw ConfigError(source, line,
                        "joint '" + joint->name +
                            "' of the chain is floating, planar or of unknown type: a joint log "
                            "has one value per joint, so only revolute, continuous, prismatic "
                            "and fixed joints can be in the chain");
    if (joint->mimic)
      throw ConfigError(source, line,
                        "joint '" + joint->name + "' of the chain mimics '" +
                            joint->mimic->joint_name +
                            "': mimic joints are not supported in the chain");
  }
  return joints;
}

JointInfo joint_info(const urdf::Joint& joint, const std::string& text) {
  JointInfo info;
  info.name = joint.name;
  info.line = element_line(text, "joint", joint.name);
  info.kind = joint.type == urdf::Joint::PRISMATIC    ? JointKind::prismatic
              : joint.type == urdf::Joint::CONTINUOUS ? JointKind::continuous
                                                      : JointKind::revolute;
  if (joint.limits && joint.type != urdf::Joint::CONTINUOUS) {
    info.has_limits = true;
    info.lower = joint.limits->lower;
    info.upper = joint.limits->upper;
  }
  return info;
}

}  // namespace

KinematicChain::KinematicChain(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
KinematicChain::KinematicChain(KinematicChain&&) noexcept = default;
KinematicChain& KinematicChain::operator=(KinematicChain&&) noexcept = default;
KinematicChain::~KinematicChain() = default;

const std::string& KinematicChain::source() const { return impl_->source; }
const std::string& KinematicChain::base() const { return impl_->base; }
const std::string& KinematicChain::tool() const { return impl_->tool; }
const std::vector<JointInfo>& KinematicChain::joints() const { return impl_->joints; }

std::vector<std::string> KinematicChain::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : impl_->joints) names.push_back(j.name);
  return names;
}

KinematicChain load_kinematic_chain(const std::filesystem::path& urdf, const std::string& base,
                                    const std::string& tool) {
  const std::string source = urdf.string();
  const std::string text = read_text(urdf);
  const urdf::ModelInterfaceSharedPtr model = parse_model(text, source);
  const auto joints = chain_joints(*model, text, source, base, tool);

  auto impl = std::make_unique<KinematicChain::Impl>();
  impl->source = source;
  impl->base = base;
  impl->tool = tool;
  for (const auto& joint : joints)
    if (joint->type != urdf::Joint::FIXED) impl->joints.push_back(joint_info(*joint, text));
  if (impl->joints.empty())
    throw ConfigError(source, 0,
                      "the chain from '" + base + "' to '" + tool +
                          "' has only fixed joints: nothing for a joint log to move");

  KDL::Tree tree;
  CollectErrors handler;
  console_bridge::useOutputHandler(&handler);
  const bool converted = kdl_parser::treeFromUrdfModel(*model, tree);
  console_bridge::restorePreviousOutputHandler();
  if (!converted || !tree.getChain(base, tool, impl->robot_chain))
    throw ConfigError(source, 0,
                      "kdl_parser could not build the chain '" + base + "' -> '" + tool + "'" +
                          (handler.errors.empty() ? "" : ": " + handler.errors));
  // The KDL chain's moving joints must be the ones checked above, in order.
  std::vector<std::string> kdl_names;
  for (const auto& segment : impl->robot_chain.segments)
    if (segment.getJoint().getType() != KDL::Joint::Fixed)
      kdl_names.push_back(segment.getJoint().getName());
  std::vector<std::string> names;
  for (const auto& j : impl->joints) names.push_back(j.name);
  if (kdl_names != names)
    throw ConfigError(source, 0, "kdl_parser's chain does not match the URDF's joints");
  impl->rebuild_with_offset();
  return KinematicChain(std::move(impl));
}

}  // namespace contactid::robot
