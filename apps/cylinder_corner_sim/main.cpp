// contactid-cylinder-sim: writes the pose stream (t,px,py,pz,qw,qx,qy,qz,label)
// and the ground truth of the cylinder-on-a-box task (examples/cylinder_corner).
// Exit codes: 0 done, 1 output could not be written, 2 bad command line or
// settings.
#include <boost/program_options.hpp>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>

#include "contactid/cylsim/cylinder_sim.hpp"
#include "contactid/io/pose_io.hpp"

namespace po = boost::program_options;
using contactid::cylsim::CylinderSimConfig;
using contactid::cylsim::kDeg;

namespace {

constexpr int kExitWriteFailed = 1;
constexpr int kExitUsage = 2;
constexpr const char* kProgram = "contactid-cylinder-sim";

bool write_file(const std::string& path, const std::string& what,
                const std::function<void(std::ostream&)>& body) {
  std::ofstream out(path);
  if (out) body(out);
  if (!out) {
    std::cerr << kProgram << ": cannot write the " << what << " file '" << path << "'\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CylinderSimConfig c;
  std::string output, truth;
  double orientation_noise_deg = 0.0, pivot_deg = c.pivot_amplitude / kDeg,
         tilt_deg = c.edge_tilt / kDeg, rock_deg = c.edge_rock_amplitude / kDeg,
         swing_deg = c.edge_swing_amplitude / kDeg;
  po::options_description desc(
      "Usage: contactid-cylinder-sim --output POSES.csv --truth TRUTH.json [options]\n"
      "A held cylinder pivots on a box's top corner, then lies across its top edge\n"
      "(free, corner, free, edge, free), with exact contact kinematics and Gaussian\n"
      "pose noise. Exit codes: 0 ok, 1 cannot write output, 2 bad options.\nOptions");
  desc.add_options()("help,h", "print this help and exit")(
      "output,o", po::value(&output)->value_name("POSES.csv"), "pose stream to write")(
      "truth,t", po::value(&truth)->value_name("TRUTH.json"), "ground truth to write")(
      "seed", po::value(&c.seed)->default_value(c.seed), "noise seed")(
      "rate", po::value(&c.rate)->default_value(c.rate), "samples per second")(
      "position-noise", po::value(&c.position_noise)->default_value(c.position_noise),
      "position noise std per axis, m")("orientation-noise-deg",
                                        po::value(&orientation_noise_deg)->default_value(0.0),
                                        "orientation noise std per axis, deg")(
      "cylinder-radius", po::value(&c.cylinder_radius)->default_value(c.cylinder_radius), "m")(
      "corner-x", po::value(&c.corner.x())->default_value(c.corner.x()), "m")(
      "corner-y", po::value(&c.corner.y())->default_value(c.corner.y()), "m")(
      "corner-z", po::value(&c.corner.z())->default_value(c.corner.z()), "m")(
      "corner-duration", po::value(&c.corner_duration)->default_value(c.corner_duration), "s")(
      "edge-duration", po::value(&c.edge_duration)->default_value(c.edge_duration), "s")(
      "free-duration", po::value(&c.free_duration)->default_value(c.free_duration), "s")(
      "pivot-deg", po::value(&pivot_deg)->default_value(pivot_deg),
      "corner: amplitude of the pivoting")(
      "edge-tilt-deg", po::value(&tilt_deg)->default_value(tilt_deg),
      "edge: mean tilt of the axis")("edge-rock-deg", po::value(&rock_deg)->default_value(rock_deg),
                                     "edge: amplitude of the rocking about the edge")(
      "edge-swing-deg", po::value(&swing_deg)->default_value(swing_deg),
      "edge: amplitude of the swing about the common normal");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << desc << '\n';
      return 0;
    }
    if (output.empty() || truth.empty()) {
      std::cerr << kProgram << ": --output and --truth are required (see --help)\n";
      return kExitUsage;
    }
    c.orientation_noise = orientation_noise_deg * kDeg;
    c.pivot_amplitude = pivot_deg * kDeg;
    c.edge_tilt = tilt_deg * kDeg;
    c.edge_rock_amplitude = rock_deg * kDeg;
    c.edge_swing_amplitude = swing_deg * kDeg;
    c.validate();
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << " (see --help)\n";
    return kExitUsage;
  }
  const contactid::cylsim::CylinderSimResult result = contactid::cylsim::simulate_cylinder(c);
  const bool ok =
      write_file(output, "pose",
                 [&](std::ostream& out) { contactid::io::write_pose_csv(out, result.noisy); }) &&
      write_file(truth, "truth", [&](std::ostream& out) {
        out << contactid::cylsim::truth_to_json(result).dump(2) << '\n';
      });
  return ok ? 0 : kExitWriteFailed;
}
