// libFuzzer target: parse_pose_tum on arbitrary bytes. Anything but a
// Trajectory meeting the parser's contract or an InputError is a finding:
// another exception escapes (libFuzzer reports the abort), a sanitizer fires,
// or the contract check aborts.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "contactid/errors.hpp"
#include "trajectory_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.tum";
  try {
    const contactid::Trajectory trajectory = contactid::io::parse_pose_tum(text, source);
    contactid::fuzz::check_trajectory(trajectory, source);
    contactid::fuzz::check_round_trip(trajectory);
  } catch (const contactid::InputError& e) {
    if (e.file() != source) contactid::fuzz::violated("InputError names another file", 0);
  }
  return 0;
}
