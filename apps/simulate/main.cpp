// contactid-simulate: writes an exact (optionally noisy) peg-in-hole pose stream
// and its ground truth. Exit codes: 0 done, 1 output could not be written,
// 2 bad command line or settings.
#include <boost/program_options.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "contactid/errors.hpp"
#include "contactid/io/pose_io.hpp"
#include "contactid/sim/simulate.hpp"

namespace po = boost::program_options;
using contactid::sim::kDeg;
using contactid::sim::SimConfig;

namespace {

constexpr int kExitWriteFailed = 1;
constexpr int kExitUsage = 2;
constexpr const char* kProgram = "contactid-simulate";

struct Cli {
  SimConfig config;
  std::string output;
  std::string truth;
};

// Angles are typed in degrees; these hold them until they are converted.
struct DegreeOptions {
  double tilt, rocking, heading, heading_step, c1_heading, c2_heading, c23_start, end_tilt;
  double wobble, retreat_tilt, spin;
};

po::options_description describe(SimConfig& c, DegreeOptions& d, Cli& cli) {
  po::options_description io("Files");
  io.add_options()("help,h", "print this help and exit")("version", "print the version and exit")(
      "output,o", po::value(&cli.output)->value_name("POSES.csv"),
      "pose stream to write (t,px,py,pz,qw,qx,qy,qz,label)")(
      "truth,t", po::value(&cli.truth)->value_name("TRUTH.json"), "ground truth to write");

  po::options_description sampling("Sampling and noise");
  sampling.add_options()("seed", po::value(&c.seed)->default_value(c.seed), "noise seed")(
      "rate", po::value(&c.rate)->default_value(c.rate), "samples per second, (0, 10000]")(
      "position-noise", po::value(&c.position_noise)->default_value(c.position_noise),
      "position noise std per axis, m")("orientation-noise", po::value<double>(),
                                        "orientation noise std per axis, rad")(
      "orientation-noise-deg", po::value<double>(), "orientation noise std per axis, deg")(
      "insertions", po::value(&c.insertions)->default_value(c.insertions),
      "insertions, each from its own heading");

  po::options_description geometry("Geometry (m)");
  geometry.add_options()("peg-radius", po::value(&c.peg_radius)->default_value(c.peg_radius), "r")(
      "peg-length", po::value(&c.peg_length)->default_value(c.peg_length),
      "L, tool origin to tip face")(
      "surface-height", po::value(&c.surface_height)->default_value(c.surface_height), "h")(
      "hole-center-x", po::value(&c.hole_center_x)->default_value(c.hole_center_x), "cx")(
      "hole-center-y", po::value(&c.hole_center_y)->default_value(c.hole_center_y), "cy")(
      "hole-radius", po::value<double>(), "R_h (default 0.0055)")(
      "clearance-ratio", po::value<double>(), "sets R_h = r (1 + X) instead of --hole-radius");

  po::options_description motion("Motion (angles in degrees, times in s)");
  motion.add_options()("tilt-deg", po::value(&d.tilt)->default_value(c.tilt / kDeg),
                       "c1 mean tilt theta1")(
      "rocking-deg", po::value(&d.rocking)->default_value(c.rocking_amplitude / kDeg),
      "c1 tilt rocking amplitude A1")(
      "rocking-cycles", po::value(&c.rocking_cycles)->default_value(c.rocking_cycles),
      "c1 rocking cycles n1")("heading-deg", po::value(&d.heading)->default_value(c.heading / kDeg),
                              "approach heading of the first insertion")(
      "heading-step-deg", po::value(&d.heading_step)->default_value(c.heading_step / kDeg),
      "heading change between insertions")(
      "c1-heading-amplitude-deg",
      po::value(&d.c1_heading)->default_value(c.c1_heading_amplitude / kDeg),
      "c1 heading oscillation B1")(
      "c1-heading-cycles", po::value(&c.c1_heading_cycles)->default_value(c.c1_heading_cycles),
      "c1 heading cycles m1")(
      "c2-heading-amplitude-deg",
      po::value(&d.c2_heading)->default_value(c.c2_heading_amplitude / kDeg),
      "c2 heading oscillation B2 (limited to 0.9 acos(r/R_h))")(
      "c2-heading-cycles", po::value(&c.c2_heading_cycles)->default_value(c.c2_heading_cycles),
      "c2 heading cycles m2")("approach-distance",
                              po::value(&c.approach_distance)->default_value(c.approach_distance),
                              "c1 slide length, m")(
      "lateral-wiggle", po::value(&c.lateral_wiggle)->default_value(c.lateral_wiggle),
      "c1 sideways excursion, m")("c23-start-tilt-deg",
                                  po::value(&d.c23_start)->default_value(c.c23_start_tilt / kDeg),
                                  "tilt where c23 begins (limited to 0.9 acos(r/R_h))")(
      "end-tilt-deg", po::value(&d.end_tilt)->default_value(c.end_tilt / kDeg),
      "tilt where c23 ends")("spin-deg-per-s",
                             po::value(&d.spin)->default_value(c.spin_rate / kDeg),
                             "spin about the peg axis during c2 and c23")(
      "spin-in-c1", po::bool_switch(&c.spin_in_c1), "spin during c1 too")(
      "c1-duration", po::value(&c.c1_duration)->default_value(c.c1_duration), "c1 duration")(
      "c2-duration", po::value(&c.c2_duration)->default_value(c.c2_duration), "c2 duration")(
      "c23-duration", po::value(&c.c23_duration)->default_value(c.c23_duration), "c23 duration")(
      "free-start-duration",
      po::value(&c.free_start_duration)->default_value(c.free_start_duration),
      "free motion before the first insertion (0: none)")(
      "free-between-duration",
      po::value(&c.free_between_duration)->default_value(c.free_between_duration),
      "free motion between insertions (0: none)")(
      "free-end-duration", po::value(&c.free_end_duration)->default_value(c.free_end_duration),
      "free motion after the last insertion (0: none)")(
      "free-lift", po::value(&c.free_lift)->default_value(c.free_lift),
      "free motion rise above the higher end, m")(
      "free-wobble-deg", po::value(&d.wobble)->default_value(c.free_wobble / kDeg),
      "free motion extra rotation, peak")(
      "retreat-height", po::value(&c.retreat_height)->default_value(c.retreat_height),
      "start/end pose height above the first/last contact pose, m")(
      "retreat-tilt-deg", po::value(&d.retreat_tilt)->default_value(c.retreat_tilt / kDeg),
      "start/end pose rotation off the first/last contact pose");

  po::options_description all;
  all.add(io).add(sampling).add(geometry).add(motion);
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
  const po::options_description options = describe(c, d, cli);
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
                 "Simulates teleoperated peg-in-hole insertions (free, c1, c2, c23) with exact\n"
                 "contact kinematics, then adds Gaussian pose noise. Negative values: use\n"
                 "--option=-1. Exit codes: 0 ok, 1 cannot write output, 2 bad options.\n"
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
    return poses_ok && truth_ok ? 0 : kExitWriteFailed;
  } catch (const contactid::ConfigError& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kExitUsage;
  }
}
