// write_pose_csv: 17 significant digits make every double read back exactly.
#include <charconv>
#include <ostream>
#include <stdexcept>
#include <string>

#include "contactid/io/pose_io.hpp"

namespace contactid::io {

namespace {

constexpr int kRoundTripDigits = 17;

void append_number(std::string& row, double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value,
                                       std::chars_format::general, kRoundTripDigits);
  row.append(buffer, ec == std::errc() ? end : buffer);
}

// Quotes only when a reader would otherwise split, trim or misread the label.
void append_label(std::string& row, const std::string& label) {
  const bool needs_quotes = label.find_first_of(",\"") != std::string::npos ||
                            (!label.empty() && (label.front() == ' ' || label.front() == '\t' ||
                                                label.back() == ' ' || label.back() == '\t'));
  if (!needs_quotes) {
    row += label;
    return;
  }
  row += '"';
  for (const char c : label) {
    if (c == '"') row += '"';
    row += c;
  }
  row += '"';
}

}  // namespace

void write_pose_csv(std::ostream& out, const Trajectory& trajectory) {
  const bool labels = trajectory.has_labels();
  if (labels && trajectory.labels.size() != trajectory.samples.size()) {
    throw std::invalid_argument("write_pose_csv: " + trajectory.source + " has " +
                                std::to_string(trajectory.labels.size()) + " labels for " +
                                std::to_string(trajectory.samples.size()) + " samples");
  }
  out << (labels ? "t,px,py,pz,qw,qx,qy,qz,label\n" : "t,px,py,pz,qw,qx,qy,qz\n");
  std::string row;
  for (std::size_t i = 0; i < trajectory.samples.size(); ++i) {
    const PoseSample& s = trajectory.samples[i];
    row.clear();
    append_number(row, s.t);
    for (const double v : s.p) {
      row += ',';
      append_number(row, v);
    }
    for (const double v : s.q) {
      row += ',';
      append_number(row, v);
    }
    if (labels) {
      const std::string& label = trajectory.labels[i];
      if (label.find_first_of("\r\n") != std::string::npos) {
        throw std::invalid_argument("write_pose_csv: label of sample " + std::to_string(i) +
                                    " of " + trajectory.source + " contains a line break");
      }
      row += ',';
      append_label(row, label);
    }
    row += '\n';
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
}

}  // namespace contactid::io
