// contactid-simulate: writes an exact (optionally noisy) peg-in-hole pose stream
// and its ground truth. Exit codes: 0 done, 1 output could not be written,
// 2 bad command line or settings.
#include <boost/program_options.hpp>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "contactid/errors.hpp"
#include "contactid/io/pose_io.hpp"
#include "contactid/sim/joint_log_output.hpp"
#include "contactid/sim/simulate.hpp"

namespace po = boost::program_options;
using contactid::sim::kDeg;
using contactid::sim::SimConfig;

namespace {

// Boost prints a default double with 17 digits ("0.0050000000000000001"); the
// help shows it as a person would write it.
template <typename T, typename V>
po::typed_value<T>* option_with_default(T* target, V value) {
  std::ostringstream text;
  text << std::setprecision(10) << static_cast<T>(value);
  return po::value(target)->default_value(static_cast<T>(value), text.str());
}

constexpr int kExitWriteFailed = 1;
constexpr int kExitUsage = 2;
constexpr const char* kProgram = "contactid-simulate";

struct Cli {
  SimConfig config;
  std::string output;
  std::string truth;
  std::string joint_output;  ///< joint log to write too; empty: none
  contactid::sim::JointLogRequest joints;
};

// The joint-log options as typed, before they are checked and converted.
struct RobotOptions {
  std::string ik_seed, tool_xyz, tool_rpy;
};

/// "a,b,c" as numbers; nullopt unless every field is a finite number.
std::optional<std::vector<double>> number_list(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string field; std::getline(in, field, ',');) {
    try {
      std::size_t used = 0;
      const double v = std::stod(field, &used);
      if (used != field.size() || !std::isfinite(v)) return std::nullopt;
      values.push_back(v);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  if (values.empty()) return std::nullopt;
  return values;
}

// Angles are typed in degrees; these hold them until they are converted.
struct DegreeOptions {
  double tilt, rocking, heading, heading_step, c1_heading, c2_heading, c23_start, end_tilt;
  double wobble, retreat_tilt, spin;
  double c4_tilt, c4_rocking, c4_heading;
  double hole_tilt_x, hole_tilt_y, grasp_tilt_x, grasp_tilt_y;
};

po::options_description describe_robot(Cli& cli, RobotOptions& r) {
  po::options_description robot(
      "Joint log (inverse kinematics with KDL; W is the chain's base link, see "
      "docs/robot-input.md)");
  robot.add_options()("joint-output", po::value(&cli.joint_output)->value_name("JOINTS.csv"),
                      "also write the insertion as a joint log (t, one column per joint, label)")(
      "robot", po::value(&cli.joints.urdf)->value_name("ROBOT.urdf"), "URDF of the arm")(
      "base", po::value(&cli.joints.base)->value_name("LINK"), "the chain's first link")(
      "tool", po::value(&cli.joints.tool)->value_name("LINK"),
      "the chain's last link (G = tool link moved by --tool-xyz/--tool-rpy)")(
      "joint-noise", option_with_default(&cli.joints.joint_noise, 0.0),
      "encoder noise std per joint, rad (m for prismatic joints)")(
      "ik-seed", po::value(&r.ik_seed)->value_name("Q1,Q2,..."),
      "joint values to start the first sample's IK from (rad); picks the arm's branch")(
      "tool-xyz", po::value(&r.tool_xyz)->value_name("X,Y,Z"),
      "G's origin in the tool link, m (as robot.tool_offset.xyz of the task)")(
      "tool-rpy", po::value(&r.tool_rpy)->value_name("R,P,Y"),
      "G's orientation in the tool link, rad, URDF roll-pitch-yaw (as robot.tool_offset.rpy)");
  return robot;
}

/// Checks and converts the joint-log options; an error message, or empty.
std::string apply_robot_options(Cli& cli, const RobotOptions& r) {
  auto& j = cli.joints;
  const bool any = !j.urdf.empty() || !j.base.empty() || !j.tool.empty() || !r.ik_seed.empty() ||
                   !r.tool_xyz.empty() || !r.tool_rpy.empty() || j.joint_noise != 0.0;
  if (cli.joint_output.empty())
    return any ? "--robot, --base, --tool, --joint-noise, --ik-seed and --tool-xyz/rpy go with "
                 "--joint-output JOINTS.csv"
               : "";
  if (j.urdf.empty() || j.base.empty() || j.tool.empty())
    return "--joint-output needs --robot ROBOT.urdf --base LINK --tool LINK";
  if (!(j.joint_noise >= 0.0) || !std::isfinite(j.joint_noise))
    return "--joint-noise must be a finite std >= 0";
  if (!r.ik_seed.empty()) {
    const auto q = number_list(r.ik_seed);
    if (!q) return "--ik-seed '" + r.ik_seed + "' is not a comma-separated list of numbers";
    j.ik_seed = Eigen::Map<const Eigen::VectorXd>(q->data(), static_cast<Eigen::Index>(q->size()));
  }
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  for (auto [text, name, out] :
       {std::tuple{&r.tool_xyz, "--tool-xyz", &xyz}, std::tuple{&r.tool_rpy, "--tool-rpy", &rpy}}) {
    if (text->empty()) continue;
    const auto v = number_list(*text);
    if (!v || v->size() != 3) return std::string(name) + " '" + *text + "' needs 3 numbers a,b,c";
    *out = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
  }
  j.tool_offset = Eigen::Isometry3d::Identity();
  j.tool_offset.translation() = xyz;
  j.tool_offset.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                               .toRotationMatrix();
  return "";
}

po::options_description describe(SimConfig& c, DegreeOptions& d, Cli& cli) {
  po::options_description io("Files");
  io.add_options()("help,h", "print this help and exit")("version", "print the version and exit")(
      "output,o", po::value(&cli.output)->value_name("POSES.csv"),
      "pose stream to write (t,px,py,pz,qw,qx,qy,qz,label)")(
      "truth,t", po::value(&cli.truth)->value_name("TRUTH.json"), "ground truth to write");

  po::options_description sampling("Sampling and noise");
  sampling.add_options()("seed", option_with_default(&c.seed, c.seed), "noise seed")(
      "rate", option_with_default(&c.rate, c.rate), "samples per second, (0, 10000]")(
      "position-noise", option_with_default(&c.position_noise, c.position_noise),
      "position noise std per axis, m")("orientation-noise", po::value<double>(),
                                        "orientation noise std per axis, rad")(
      "orientation-noise-deg", po::value<double>(), "orientation noise std per axis, deg")(
      "insertions", option_with_default(&c.insertions, c.insertions),
      "insertions, each from its own heading");

  po::options_description geometry("Geometry (m)");
  geometry.add_options()("peg-radius", option_with_default(&c.peg_radius, c.peg_radius), "r")(
      "peg-length", option_with_default(&c.peg_length, c.peg_length), "L, tool origin to tip face")(
      "surface-height", option_with_default(&c.surface_height, c.surface_height), "h")(
      "hole-center-x", option_with_default(&c.hole_center_x, c.hole_center_x), "cx")(
      "hole-center-y", option_with_default(&c.hole_center_y, c.hole_center_y), "cy")(
      "hole-radius", po::value<double>(), "R_h (default 0.0055)")(
      "clearance-ratio", po::value<double>(), "sets R_h = r (1 + X) instead of --hole-radius");

  po::options_description motion("Motion (angles in degrees, times in s)");
  motion.add_options()("tilt-deg", option_with_default(&d.tilt, c.tilt / kDeg),
                       "c1 mean tilt theta1")(
      "rocking-deg", option_with_default(&d.rocking, c.rocking_amplitude / kDeg),
      "c1 tilt rocking amplitude A1")(
      "rocking-cycles", option_with_default(&c.rocking_cycles, c.rocking_cycles),
      "c1 rocking cycles n1")("heading-deg", option_with_default(&d.heading, c.heading / kDeg),
                              "approach heading of the first insertion")(
      "heading-step-deg", option_with_default(&d.heading_step, c.heading_step / kDeg),
      "heading change between insertions")(
      "c1-heading-amplitude-deg", option_with_default(&d.c1_heading, c.c1_heading_amplitude / kDeg),
      "c1 heading oscillation B1")("c1-heading-cycles",
                                   option_with_default(&c.c1_heading_cycles, c.c1_heading_cycles),
                                   "c1 heading cycles m1")(
      "c2-heading-amplitude-deg", option_with_default(&d.c2_heading, c.c2_heading_amplitude / kDeg),
      "c2 heading oscillation B2 (limited to 0.9 acos(r/R_h))")(
      "c2-heading-cycles", option_with_default(&c.c2_heading_cycles, c.c2_heading_cycles),
      "c2 heading cycles m2")("approach-distance",
                              option_with_default(&c.approach_distance, c.approach_distance),
                              "c1 slide length, m")(
      "lateral-wiggle", option_with_default(&c.lateral_wiggle, c.lateral_wiggle),
      "c1 sideways excursion, m")("c23-start-tilt-deg",
                                  option_with_default(&d.c23_start, c.c23_start_tilt / kDeg),
                                  "tilt where c23 begins (limited to 0.9 acos(r/R_h))")(
      "end-tilt-deg", option_with_default(&d.end_tilt, c.end_tilt / kDeg), "tilt where c23 ends")(
      "spin-deg-per-s", option_with_default(&d.spin, c.spin_rate / kDeg),
      "spin about the peg axis during c2 and c23")("spin-in-c1", po::bool_switch(&c.spin_in_c1),
                                                   "spin during c1 too")(
      "exact-rim-tangency", po::bool_switch(&c.exact_rim_tangency),
      "in c2 the peg's side is tangent to the rim (the contact generator turns with the heading); "
      "default: the underside generator, the paper's model")(
      "c1-duration", option_with_default(&c.c1_duration, c.c1_duration), "c1 duration")(
      "c2-duration", option_with_default(&c.c2_duration, c.c2_duration), "c2 duration")(
      "c23-duration", option_with_default(&c.c23_duration, c.c23_duration), "c23 duration")(
      "free-start-duration", option_with_default(&c.free_start_duration, c.free_start_duration),
      "free motion before the first insertion (0: none)")(
      "free-between-duration",
      option_with_default(&c.free_between_duration, c.free_between_duration),
      "free motion between insertions (0: none)")(
      "free-end-duration", option_with_default(&c.free_end_duration, c.free_end_duration),
      "free motion after the last insertion (0: none)")(
      "free-lift", option_with_default(&c.free_lift, c.free_lift),
      "free motion rise above the higher end, m")(
      "free-wobble-deg", option_with_default(&d.wobble, c.free_wobble / kDeg),
      "free motion extra rotation, peak")(
      "retreat-height", option_with_default(&c.retreat_height, c.retreat_height),
      "start/end pose height above the first/last contact pose, m")(
      "retreat-tilt-deg", option_with_default(&d.retreat_tilt, c.retreat_tilt / kDeg),
      "start/end pose rotation off the first/last contact pose");

  po::options_description probe(
      "c4 probe before each insertion: the tip rim on the hole rim (off unless --c4-duration > 0)");
  probe.add_options()("c4-duration", option_with_default(&c.c4_duration, c.c4_duration),
                      "probe duration, s (0: none); free motion follows it")(
      "c4-tilt-deg", option_with_default(&d.c4_tilt, c.c4_tilt / kDeg),
      "mean tilt, away from the hole")(
      "c4-rocking-deg", option_with_default(&d.c4_rocking, c.c4_rocking_amplitude / kDeg),
      "tilt oscillation, one cycle")(
      "c4-heading-amplitude-deg", option_with_default(&d.c4_heading, c.c4_heading_amplitude / kDeg),
      "heading oscillation, two cycles")(
      "c4-depth", option_with_default(&c.c4_depth, c.c4_depth),
      "mean depth of the lowest tip rim point below the surface, m")(
      "c4-depth-amplitude", option_with_default(&c.c4_depth_amplitude, c.c4_depth_amplitude),
      "its oscillation, three cycles, m")(
      "c4-lateral", option_with_default(&c.c4_lateral, c.c4_lateral),
      "offset of the rim crossings' midpoint from the hole axis along their chord, m (> 0: "
      "one contact point)")("c4-lateral-amplitude",
                            option_with_default(&c.c4_lateral_amplitude, c.c4_lateral_amplitude),
                            "its oscillation, one cycle, m");

  po::options_description imperfect("Imperfections of a real insertion (all off by default)");
  imperfect.add_options()("compliance", option_with_default(&c.compliance, c.compliance),
                          "peak depth the peg presses into its contacts, m")(
      "bounce-rate", option_with_default(&c.bounce_rate, c.bounce_rate),
      "expected bounces per second of c1 and c2 (samples in a bounce are labelled free)")(
      "bounce-duration", option_with_default(&c.bounce_duration, c.bounce_duration),
      "duration of a bounce, s")("bounce-height",
                                 option_with_default(&c.bounce_height, c.bounce_height),
                                 "peak lift of a bounce, m")(
      "rim-slip", option_with_default(&c.rim_slip, c.rim_slip),
      "peak slide of the c2 rim contact along the rim (out and back), m");

  po::options_description misaligned("Misalignments (degrees, each within +-10, all 0 by default)");
  misaligned.add_options()(
      "hole-tilt-x-deg", option_with_default(&d.hole_tilt_x, c.hole_tilt_x / kDeg),
      "x of the hole tilt R_e = exp([x, y, 0]^): the surface and hole axis turned about the hole "
      "centre on the surface")("hole-tilt-y-deg",
                               option_with_default(&d.hole_tilt_y, c.hole_tilt_y / kDeg),
                               "y of the hole tilt")(
      "grasp-tilt-x-deg", option_with_default(&d.grasp_tilt_x, c.grasp_tilt_x / kDeg),
      "x of the grasp tilt R_g = exp([x, y, 0]^) of the peg in the reported tool frame G: "
      "R_WG' = R_WG R_g")("grasp-tilt-y-deg",
                          option_with_default(&d.grasp_tilt_y, c.grasp_tilt_y / kDeg),
                          "y of the grasp tilt");

  po::options_description all;
  all.add(io).add(sampling).add(geometry).add(motion).add(probe).add(imperfect).add(misaligned);
  return all;
}

int usage_error(const std::string& message) {
  std::cerr << kProgram << ": " << message << "\n(see " << kProgram << " --help)\n";
  return kExitUsage;
}

// Parses argv into `cli`; returns an exit code when the program should stop now.
std::optional<int> parse(int argc, char** argv, Cli& cli) {
  SimConfig& c = cli.config;
  DegreeOptions d{};
  RobotOptions robot_options;
  po::options_description options = describe(c, d, cli);
  options.add(describe_robot(cli, robot_options));
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, options), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    return usage_error(e.what());
  }
  if (vm.count("help")) {
    std::cout << "Usage: " << kProgram
              << " --output POSES.csv --truth TRUTH.json [options]\n"
                 "Simulates teleoperated peg-in-hole insertions (free, c1, c2, c23; c4 optionally) "
                 "with exact\n"
                 "contact kinematics, optionally through a tilted hole and a tilted grasp, then\n"
                 "adds Gaussian pose noise. Negative values: use --option=-1. Exit codes: 0 ok,\n"
                 "1 cannot write output, 2 bad options.\n"
              << options << "\n";
    return 0;
  }
  if (vm.count("version")) {
    std::cout << kProgram << " " << CONTACTID_VERSION << "\n";
    return 0;
  }
  if (cli.output.empty()) return usage_error("--output is required");
  if (cli.truth.empty()) return usage_error("--truth is required");
  if (vm.count("orientation-noise") && vm.count("orientation-noise-deg")) {
    return usage_error("give --orientation-noise or --orientation-noise-deg, not both");
  }
  if (const std::string problem = apply_robot_options(cli, robot_options); !problem.empty())
    return usage_error(problem);
  if (vm.count("hole-radius") && vm.count("clearance-ratio")) {
    return usage_error("give --hole-radius or --clearance-ratio, not both");
  }
  if (vm.count("orientation-noise")) c.orientation_noise = vm["orientation-noise"].as<double>();
  if (vm.count("orientation-noise-deg")) {
    c.orientation_noise = vm["orientation-noise-deg"].as<double>() * kDeg;
  }
  if (vm.count("hole-radius")) c.hole_radius = vm["hole-radius"].as<double>();
  if (vm.count("clearance-ratio")) {
    const double x = vm["clearance-ratio"].as<double>();
    if (!(x > 0.0) || !std::isfinite(x)) {
      return usage_error("--clearance-ratio " + std::to_string(x) + " must be > 0");
    }
    c.hole_radius = c.peg_radius * (1.0 + x);
  }
  c.tilt = d.tilt * kDeg;
  c.rocking_amplitude = d.rocking * kDeg;
  c.heading = d.heading * kDeg;
  c.heading_step = d.heading_step * kDeg;
  c.c1_heading_amplitude = d.c1_heading * kDeg;
  c.c2_heading_amplitude = d.c2_heading * kDeg;
  c.c23_start_tilt = d.c23_start * kDeg;
  c.end_tilt = d.end_tilt * kDeg;
  c.free_wobble = d.wobble * kDeg;
  c.retreat_tilt = d.retreat_tilt * kDeg;
  c.spin_rate = d.spin * kDeg;
  c.c4_tilt = d.c4_tilt * kDeg;
  c.c4_rocking_amplitude = d.c4_rocking * kDeg;
  c.c4_heading_amplitude = d.c4_heading * kDeg;
  c.hole_tilt_x = d.hole_tilt_x * kDeg;
  c.hole_tilt_y = d.hole_tilt_y * kDeg;
  c.grasp_tilt_x = d.grasp_tilt_x * kDeg;
  c.grasp_tilt_y = d.grasp_tilt_y * kDeg;

  const auto errors = contactid::sim::config_errors(c);
  if (!errors.empty()) {
    for (const auto& e : errors) std::cerr << kProgram << ": invalid setting " << e << "\n";
    return kExitUsage;
  }
  return std::nullopt;
}

bool write_file(const std::string& path, const std::string& what, auto&& writer) {
  std::ofstream out(path, std::ios::binary);
  if (out) writer(out);
  out.flush();
  if (!out) {
    std::cerr << kProgram << ": cannot write " << what << " '" << path << "'\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Cli cli;
  if (const auto code = parse(argc, argv, cli)) return *code;
  try {
    const auto result = contactid::sim::simulate(cli.config);
    const bool poses_ok = write_file(cli.output, "pose stream", [&](std::ostream& out) {
      contactid::io::write_pose_csv(out, result.trajectory);
    });
    const bool truth_ok = write_file(cli.truth, "truth", [&](std::ostream& out) {
      out << contactid::sim::truth_to_json(result).dump(2) << "\n";
    });
    bool joints_ok = true;
    if (!cli.joint_output.empty()) {
      const auto log = contactid::sim::simulate_joint_log(result, cli.joints);
      joints_ok = write_file(cli.joint_output, "joint log", [&](std::ostream& out) {
        contactid::robot::write_joint_csv(out, log);
      });
    }
    return poses_ok && truth_ok && joints_ok ? 0 : kExitWriteFailed;
  } catch (const contactid::ConfigError& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const contactid::InputError& e) {
    // Only the joint log raises this: a pose the arm cannot reach.
    std::cerr << kProgram << ": joint log: " << e.what() << "\n";
    return kExitUsage;
  }
}
