// Reading and writing pose streams (DESIGN.md section 2).
//
// Two input formats:
//
// * CSV: a header line, then one row per sample. Columns are found by name,
//   in any order: t, px, py, pz, qw, qx, qy, qz are required (q is Hamilton,
//   w first); an optional `label` column is kept as text, one entry per
//   sample, in Trajectory::labels; any other column is ignored. Fields may be
//   quoted ("..." with "" for a literal quote, so a label may contain commas);
//   spaces around a field are trimmed; blank lines are skipped; LF and CRLF
//   line endings are both accepted, as is a UTF-8 byte-order mark. A quoted
//   field cannot span lines. Every row must have exactly as many fields as
//   the header.
// * TUM (the TUM RGB-D benchmark's trajectory format): `t tx ty tz qx qy qz qw`
//   per line, whitespace separated, w LAST; lines whose first non-blank
//   character is '#' are comments; blank lines are skipped.
//
// Contract of every parsed Trajectory:
//   - source is the name given (read_pose_file: the path), and each
//     PoseSample::line is the sample's 1-based line in the text;
//   - at least one sample;
//   - every number is finite;
//   - t is strictly increasing;
//   - q is a unit quaternion. Input quaternions whose norm is within
//     kQuaternionNormTolerance of 1 are normalised silently (recorders round
//     them); those already unit to rounding are kept bit for bit so that
//     write_pose_csv -> parse round trips are exact; any other is an error.
//
// Every violation throws contactid::InputError(source, line, reason), with
// line 0 only where no line applies (empty input, unreadable file).
#pragma once

#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>

#include "contactid/pose.hpp"

namespace contactid::io {

/// How far | ||q|| - 1 | may be from 0 before a quaternion is refused.
inline constexpr double kQuaternionNormTolerance = 1e-3;

/// Parses a pose CSV held in `text`; `source` names it in messages.
/// \throw InputError on any malformed or invalid content (see above).
Trajectory parse_pose_csv(std::string_view text, const std::string& source);

/// The CSV reader one line at a time, for a stream that arrives as it is
/// written (contactid-estimate --stream): the same header rules, per-row
/// checks and messages as parse_pose_csv, with memory independent of the
/// stream's length (only the previous sample is kept, for the time check).
class PoseCsvLineReader {
 public:
  /// `source` names the stream in messages ("<stdin>").
  explicit PoseCsvLineReader(std::string source);
  ~PoseCsvLineReader();
  PoseCsvLineReader(const PoseCsvLineReader&) = delete;
  PoseCsvLineReader& operator=(const PoseCsvLineReader&) = delete;

  /// Reads the next line (its "\n" removed; a "\r" before it and a UTF-8
  /// byte-order mark on line 1 are dropped). Returns true and sets `sample`
  /// when it is a data row; false for the header and blank lines.
  /// \throw InputError(source, line, reason) as parse_pose_csv.
  bool feed(std::string_view line, PoseSample& sample);
  /// The label of the last data row (empty without a label column).
  const std::string& label() const { return label_; }
  bool has_label() const;
  /// Lines fed so far (the 1-based number of the last one).
  std::size_t line_number() const { return number_; }
  /// At the end of the stream. \throw InputError(source, 0, ...) as
  /// parse_pose_csv when no sample was read.
  void finish() const;

 private:
  struct Header;
  std::string source_;
  std::unique_ptr<Header> header_;
  std::size_t number_ = 0;
  PoseSample previous_;
  bool have_previous_ = false;
  std::string label_;
};

/// Parses a TUM trajectory (`t tx ty tz qx qy qz qw`) held in `text`.
/// \throw InputError on any malformed or invalid content (see above).
Trajectory parse_pose_tum(std::string_view text, const std::string& source);

/// Reads the whole file into one buffer and parses it: extension .tum -> TUM,
/// .csv -> CSV (case-insensitive); otherwise the first line that is neither
/// blank nor a '#' comment decides: it contains ',' -> CSV, else TUM.
/// \throw InputError(path, 0, "cannot open ...") when the file is unreadable,
///        and any error of the parsers.
Trajectory read_pose_file(const std::filesystem::path& path);

/// Writes `trajectory` as pose CSV: header t,px,py,pz,qw,qx,qy,qz (plus
/// `label` when the trajectory has labels), one row per sample, every number
/// with 17 significant digits so that parsing gives back the same doubles.
/// Labels are quoted when they need it. Stream failures are left in `out`'s
/// state for the caller to check.
/// \throw std::invalid_argument if labels are present but not one per sample,
///        or a label contains a line break (a row must stay one line).
void write_pose_csv(std::ostream& out, const Trajectory& trajectory);

}  // namespace contactid::io
