// parse_joint_csv / read_joint_csv / write_joint_csv (format in joint_log.hpp).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>

#include "contactid/errors.hpp"
#include "contactid/robot/joint_log.hpp"
#include "csv_line.hpp"

namespace contactid::robot {
namespace {

constexpr int kIgnored = -1;
constexpr int kTime = -2;
constexpr int kLabel = -3;

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// Per header column: the joint index, kTime, kLabel or kIgnored.
std::vector<int> column_roles(const std::vector<std::string>& header,
                              const std::vector<std::string>& joints, const std::string& source,
                              std::size_t line) {
  for (std::size_t i = 0; i < header.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (header[i] == header[j])
        throw InputError(source, line,
                         "duplicate column name '" + header[i] + "' (columns " +
                             std::to_string(j + 1) + " and " + std::to_string(i + 1) + ")");
  std::vector<int> roles(header.size(), kIgnored);
  std::vector<bool> found(joints.size(), false);
  bool has_time = false;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "t") {
      roles[i] = kTime;
      has_time = true;
    } else if (header[i] == "label") {
      roles[i] = kLabel;
    }
    for (std::size_t j = 0; j < joints.size(); ++j)
      if (header[i] == joints[j]) {
        roles[i] = static_cast<int>(j);
        found[j] = true;
      }
  }
  std::vector<std::string> missing;
  std::vector<std::string> hints;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (found[j]) continue;
    missing.push_back("'" + joints[j] + "'");
    // A near miss among the columns nothing reads is most likely this joint.
    for (std::size_t i = 0; i < header.size(); ++i)
      if (roles[i] == kIgnored && edit_distance(header[i], joints[j]) <= 2)
        hints.push_back("column '" + header[i] + "' may be '" + joints[j] + "'");
  }
  if (!has_time) missing.insert(missing.begin(), "'t'");
  if (!missing.empty()) {
    std::string reason = "missing column" + std::string(missing.size() > 1 ? "s " : " ") +
                         join(missing) + "; a joint log needs t and one column per joint of " +
                         "the chain, named as in the URDF: " + join(joints) +
                         " (columns found: " + join(header) + ")";
    if (!hints.empty()) reason += "; " + join(hints) + "?";
    throw InputError(source, line, reason);
  }
  return roles;
}

double parse_value(const std::string& text, const std::string& column, const std::string& source,
                   std::size_t line) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (!text.empty() && *begin == '+') ++begin;
  const auto [stop, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || stop != end)
    throw InputError(source, line, "column '" + column + "': '" + text + "' is not a number");
  if (!std::isfinite(value))
    throw InputError(source, line, "column '" + column + "': " + text + " is not finite");
  return value;
}

/// The shortest text that reads back as x (0.1, not 0.10000000000000001).
std::string format_number(double x) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return ec == std::errc() ? std::string(buffer, end) : std::to_string(x);
}

}  // namespace

JointLog parse_joint_csv(std::string_view text, const std::string& source,
                         const std::vector<std::string>& joint_names) {
  JointLog log;
  log.source = source;
  log.joint_names = joint_names;
  std::vector<int> roles;
  std::size_t header_line = 0;
  bool has_label = false;
  std::vector<double> values;  // row-major, joints per sample
  std::size_t number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t newline = text.find('\n', pos);
    const std::size_t end = newline == std::string_view::npos ? text.size() : newline;
    std::string_view line = detail::clean_line(text.substr(pos, end - pos), number == 0);
    ++number;
    pos = end + 1;
    if (detail::is_blank(line)) {
      if (newline == std::string_view::npos) break;
      continue;
    }
    const std::vector<std::string> fields = detail::split_csv_line(line, source, number);
    if (header_line == 0) {
      header_line = number;
      roles = column_roles(fields, joint_names, source, number);
      for (int r : roles) has_label = has_label || r == kLabel;
    } else {
      if (fields.size() != roles.size())
        throw InputError(source, number,
                         "row has " + std::to_string(fields.size()) +
                             " fields but the header (line " + std::to_string(header_line) +
                             ") has " + std::to_string(roles.size()));
      std::vector<double> row(joint_names.size());
      double t = 0.0;
      std::string label;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (roles[i] == kTime) t = parse_value(fields[i], "t", source, number);
        if (roles[i] == kLabel) label = fields[i];
        if (roles[i] >= 0)
          row[static_cast<std::size_t>(roles[i])] = parse_value(
              fields[i], joint_names[static_cast<std::size_t>(roles[i])], source, number);
      }
      if (!log.t.empty() && !(t > log.t.back()))
        throw InputError(source, number,
                         "t = " + format_number(t) + " is not after the previous sample's t = " +
                             format_number(log.t.back()) + " (line " +
                             std::to_string(log.lines.back()) + "); time must increase strictly");
      log.t.push_back(t);
      log.lines.push_back(number);
      values.insert(values.end(), row.begin(), row.end());
      if (has_label) log.labels.push_back(label);
    }
    if (newline == std::string_view::npos) break;
  }
  if (header_line == 0) throw InputError(source, 0, "no joint samples (empty file)");
  if (log.t.empty()) throw InputError(source, header_line, "no joint samples after the header");
  const auto n = static_cast<Eigen::Index>(log.t.size());
  const auto dof = static_cast<Eigen::Index>(joint_names.size());
  log.q = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), n, dof);
  return log;
}

JointLog read_joint_csv(const std::filesystem::path& path,
                        const std::vector<std::string>& joint_names) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), 0, "is a directory, not a joint log");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot open the joint log");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_joint_csv(text.str(), path.string(), joint_names);
}

bool looks_like_joint_log(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string raw;
  bool first = true;
  while (std::getline(in, raw)) {
    const std::string_view line = detail::clean_line(raw, first);
    first = false;
    if (detail::is_blank(line)) continue;
    if (line.find(',') == std::string_view::npos) return false;  // TUM or not a header
    std::vector<std::string> names;
    try {
      names = detail::split_csv_line(line, path.string(), 1);
    } catch (const InputError&) {
      return false;
    }
    const auto has = [&](const char* n) {
      return std::find(names.begin(), names.end(), n) != names.end();
    };
    bool pose = false;
    for (const char* n : {"px", "py", "pz", "qw", "qx", "qy", "qz"}) pose = pose || has(n);
    const std::size_t other = names.size() - (has("t") ? 1 : 0) - (has("label") ? 1 : 0);
    return has("t") && !pose && other > 0;
  }
  return false;
}

void write_joint_csv(std::ostream& out, const JointLog& log) {
  const bool labels = !log.labels.empty();
  out << "t";
  for (const auto& name : log.joint_names) out << ',' << name;
  out << (labels ? ",label\n" : "\n");
  out << std::setprecision(17);
  for (std::size_t i = 0; i < log.size(); ++i) {
    out << log.t[i];
    for (Eigen::Index j = 0; j < log.q.cols(); ++j)
      out << ',' << log.q(static_cast<Eigen::Index>(i), j);
    if (labels) {
      const std::string& label = log.labels[i];
      if (label.find_first_of(",\"") == std::string::npos) {
        out << ',' << label;
      } else {
        std::string escaped;
        for (char c : label) escaped += c == '"' ? std::string("\"\"") : std::string(1, c);
        out << ",\"" << escaped << '"';
      }
    }
    out << '\n';
  }
}

}  // namespace contactid::robot
