// parse_pose_tum: the TUM RGB-D trajectory format, `t tx ty tz qx qy qz qw`.
#include <array>
#include <string>

#include "contactid/errors.hpp"
#include "contactid/io/pose_io.hpp"
#include "pose_checks.hpp"
#include "text_scan.hpp"

namespace contactid::io {

namespace {

constexpr std::size_t kTumFields = 8;
constexpr std::array<std::string_view, kTumFields> kTumNames = {"t",  "tx", "ty", "tz",
                                                                "qx", "qy", "qz", "qw"};
constexpr std::string_view kWhitespace = " \t\r\v\f";

// The parser proper; its public wrapper adds the truncation note.
Trajectory read_tum(std::string_view text, const std::string& source) {
  Trajectory trajectory;
  trajectory.source = source;
  trajectory.samples.reserve(detail::count_lines(text));
  detail::LineCursor lines(text);
  std::string_view line;
  bool any_content = false;

  while (lines.next(line)) {
    if (detail::is_blank(line)) continue;
    any_content = true;
    if (detail::is_comment(line)) continue;
    const std::size_t number = lines.number();

    std::array<std::string_view, kTumFields> fields{};
    std::size_t count = 0;
    std::size_t pos = line.find_first_not_of(kWhitespace);
    while (pos != std::string_view::npos) {
      const std::size_t end = line.find_first_of(kWhitespace, pos);
      const std::string_view token =
          line.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
      if (count < kTumFields) fields[count] = token;
      ++count;
      pos = end == std::string_view::npos ? end : line.find_first_not_of(kWhitespace, end);
    }
    if (count != kTumFields) {
      throw InputError(source, number,
                       "expected 8 whitespace-separated fields 't tx ty tz qx qy qz qw', found " +
                           std::to_string(count));
    }

    std::array<double, kTumFields> v{};
    for (std::size_t k = 0; k < kTumFields; ++k) {
      v[k] = detail::parse_number(fields[k], kTumNames[k], source, number);
    }
    PoseSample sample;
    sample.line = number;
    sample.t = v[0];
    sample.p = {v[1], v[2], v[3]};
    sample.q = {v[7], v[4], v[5], v[6]};  // TUM stores w last; PoseSample w first
    detail::validate_sample(
        sample, trajectory.samples.empty() ? nullptr : &trajectory.samples.back(), source);
    trajectory.samples.push_back(sample);
  }

  detail::require_samples(trajectory, any_content ? "only comments" : "empty file");
  return trajectory;
}

}  // namespace

Trajectory parse_pose_tum(std::string_view text, const std::string& source) {
  try {
    return read_tum(text, source);
  } catch (const InputError& e) {
    throw detail::note_if_truncated(e, text);
  }
}

}  // namespace contactid::io
