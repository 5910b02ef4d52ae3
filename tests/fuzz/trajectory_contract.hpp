// The contract every Trajectory from the pose parsers must meet
// (contactid/io/pose_io.hpp), checked on whatever the fuzzer's input parsed
// to. A violation aborts, which libFuzzer reports as a crash with the input.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "contactid/io/pose_io.hpp"

namespace contactid::fuzz {

[[noreturn]] inline void violated(const char* what, std::size_t index) {
  std::fprintf(stderr, "trajectory contract violated at sample %zu: %s\n", index, what);
  std::abort();
}

inline void check_trajectory(const Trajectory& trajectory, const std::string& source) {
  if (trajectory.source != source) violated("source is not the name given", 0);
  if (trajectory.samples.empty()) violated("no samples", 0);
  if (trajectory.has_labels() && trajectory.labels.size() != trajectory.samples.size())
    violated("labels are not one per sample", 0);
  for (std::size_t i = 0; i < trajectory.samples.size(); ++i) {
    const PoseSample& s = trajectory.samples[i];
    if (s.line == 0) violated("line 0", i);
    if (i > 0 && !(s.line > trajectory.samples[i - 1].line)) violated("lines not increasing", i);
    if (!std::isfinite(s.t)) violated("t not finite", i);
    if (i > 0 && !(s.t > trajectory.samples[i - 1].t)) violated("t not strictly increasing", i);
    double squared = 0.0;
    for (double c : s.p)
      if (!std::isfinite(c)) violated("p not finite", i);
    for (double c : s.q) {
      if (!std::isfinite(c)) violated("q not finite", i);
      squared += c * c;
    }
    if (!(std::abs(std::sqrt(squared) - 1.0) <= 1e-12)) violated("q not unit", i);
  }
}

/// write_pose_csv then parse_pose_csv must give back the same doubles.
inline void check_round_trip(const Trajectory& trajectory) {
  for (const std::string& label : trajectory.labels)
    if (label.find_first_of("\r\n") != std::string::npos) return;  // not writable, by contract
  std::ostringstream out;
  io::write_pose_csv(out, trajectory);
  const Trajectory back = io::parse_pose_csv(out.str(), trajectory.source);
  if (back.samples.size() != trajectory.samples.size()) violated("round trip: sample count", 0);
  if (back.labels != trajectory.labels) violated("round trip: labels", 0);
  for (std::size_t i = 0; i < back.samples.size(); ++i) {
    const PoseSample &a = trajectory.samples[i], &b = back.samples[i];
    if (a.t != b.t || a.p != b.p || a.q != b.q) violated("round trip: values differ", i);
  }
}

}  // namespace contactid::fuzz
