// parse_pose_csv: the header decides which field of a row feeds which value;
// rows are then read as views into the text, so only labels allocate.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "contactid/errors.hpp"
#include "contactid/io/pose_io.hpp"
#include "csv_fields.hpp"
#include "pose_checks.hpp"
#include "text_scan.hpp"

namespace contactid::io {

namespace {

using detail::CsvField;
using detail::CsvFieldReader;

// Order of the roles: t, p (x, y, z), q (w, x, y, z), then the label.
constexpr std::array<std::string_view, 8> kRequired = {"t",  "px", "py", "pz",
                                                       "qw", "qx", "qy", "qz"};
constexpr int kLabelRole = 8;
constexpr int kIgnored = -1;
constexpr std::size_t kRoleCount = 9;

struct CsvHeader {
  std::vector<int> roles;  // per column: index into kRequired, kLabelRole or kIgnored
  bool has_label = false;
};

CsvHeader parse_header(std::string_view line, const std::string& source, std::size_t number) {
  std::vector<std::string_view> names;
  CsvFieldReader reader(line, source, number);
  CsvField field;
  while (reader.next(field)) names.push_back(field.text);

  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (names[i] == names[j]) {
        throw InputError(source, number,
                         "duplicate column name '" + std::string(names[i]) + "' (columns " +
                             std::to_string(j + 1) + " and " + std::to_string(i + 1) + ")");
      }
    }
  }

  CsvHeader header;
  header.roles.assign(names.size(), kIgnored);
  std::string missing;
  for (std::size_t role = 0; role < kRequired.size(); ++role) {
    bool found = false;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == kRequired[role]) {
        header.roles[i] = static_cast<int>(role);
        found = true;
      }
    }
    if (!found) missing += (missing.empty() ? "'" : ", '") + std::string(kRequired[role]) + "'";
  }
  if (!missing.empty()) {
    throw InputError(source, number,
                     "missing required column " + missing + "; the header found is " + "'" +
                         std::string(detail::trim(line)) + "'" +
                         ", expected t,px,py,pz,qw,qx,qy,qz (any order)");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "label") {
      header.roles[i] = kLabelRole;
      header.has_label = true;
    }
  }
  return header;
}

// One data row (not blank): its fields by the header's roles, the numbers
// and the validity rules. `label` receives the label when the header has one.
PoseSample read_row(std::string_view line, std::size_t number, const CsvHeader& header,
                    std::size_t header_line, const std::string& source, const PoseSample* previous,
                    std::string* label) {
  const std::size_t columns = header.roles.size();
  std::array<CsvField, kRoleCount> picked{};
  std::size_t count = 0;
  CsvFieldReader reader(line, source, number);
  CsvField field;
  while (reader.next(field)) {
    if (count < columns && header.roles[count] != kIgnored) picked[header.roles[count]] = field;
    ++count;
  }
  if (count != columns) {
    throw InputError(source, number,
                     "row has " + std::to_string(count) + " fields but the header (line " +
                         std::to_string(header_line) + ") has " + std::to_string(columns));
  }

  PoseSample sample;
  sample.line = number;
  auto value = [&](std::size_t role) {
    return detail::parse_number(picked[role].text, kRequired[role], source, number);
  };
  sample.t = value(0);
  for (std::size_t k = 0; k < 3; ++k) sample.p[k] = value(1 + k);
  for (std::size_t k = 0; k < 4; ++k) sample.q[k] = value(4 + k);
  detail::validate_sample(sample, previous, source);
  if (label) *label = detail::unescape_csv(picked[kLabelRole]);
  return sample;
}

// The parser proper; its public wrapper adds the truncation note.
Trajectory read_csv(std::string_view text, const std::string& source) {
  Trajectory trajectory;
  trajectory.source = source;
  detail::LineCursor lines(text);
  std::string_view line;

  bool have_header = false;
  while (lines.next(line)) {
    if (!detail::is_blank(line)) {
      have_header = true;
      break;
    }
  }
  if (!have_header) throw InputError(source, 0, "no pose samples (empty file)");
  const std::size_t header_line = lines.number();
  const CsvHeader header = parse_header(line, source, header_line);

  const std::size_t capacity = detail::count_lines(text);
  trajectory.samples.reserve(capacity);
  if (header.has_label) trajectory.labels.reserve(capacity);

  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    trajectory.samples.push_back(
        read_row(line, lines.number(), header, header_line, source,
                 trajectory.samples.empty() ? nullptr : &trajectory.samples.back(),
                 header.has_label ? &trajectory.labels.emplace_back() : nullptr));
  }

  detail::require_samples(trajectory, "only a header, on line " + std::to_string(header_line));
  return trajectory;
}

}  // namespace

struct PoseCsvLineReader::Header : CsvHeader {
  std::size_t line = 0;
};

PoseCsvLineReader::PoseCsvLineReader(std::string source) : source_(std::move(source)) {}
PoseCsvLineReader::~PoseCsvLineReader() = default;

bool PoseCsvLineReader::feed(std::string_view line, PoseSample& sample) {
  ++number_;
  if (number_ == 1) line = detail::strip_bom(line);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (detail::is_blank(line)) return false;
  if (!header_) {
    header_ = std::make_unique<Header>();
    static_cast<CsvHeader&>(*header_) = parse_header(line, source_, number_);
    header_->line = number_;
    return false;
  }
  sample = read_row(line, number_, *header_, header_->line, source_,
                    have_previous_ ? &previous_ : nullptr, header_->has_label ? &label_ : nullptr);
  previous_ = sample;
  have_previous_ = true;
  return true;
}

bool PoseCsvLineReader::has_label() const { return header_ && header_->has_label; }

void PoseCsvLineReader::finish() const {
  if (!header_) throw InputError(source_, 0, "no pose samples (empty file)");
  if (!have_previous_)
    throw InputError(
        source_, 0,
        "no pose samples (only a header, on line " + std::to_string(header_->line) + ")");
}

Trajectory parse_pose_csv(std::string_view text, const std::string& source) {
  try {
    return read_csv(text, source);
  } catch (const InputError& e) {
    throw detail::note_if_truncated(e, text);
  }
}

}  // namespace contactid::io
