// Joint-angle logs: a header line, then one row per sample, with a `t` column
// (seconds, strictly increasing) and one column per moving joint of the chain,
// named as the URDF names the joint (values in the URDF's units: rad, or m for
// prismatic joints). Columns are found by name in any order; a `label` column
// is kept as text; every other column is ignored. Fields may be quoted ("..."
// with "" for a quote); spaces around a field are trimmed; blank lines are
// skipped; LF and CRLF endings and a UTF-8 byte-order mark are accepted.
//
// Every violation throws InputError(file, line, reason): a joint column
// missing (the message names it, the chain's joints and, for a near miss, the
// column it probably is), a duplicate column, a row with the wrong number of
// fields, a value that is not a finite number, t not increasing, no rows.
// Joint limits are checked separately (joint_limits.hpp): they warn.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace contactid::robot {

struct JointLog {
  std::string source;                    ///< file name for messages
  std::vector<std::string> joint_names;  ///< the columns of `q`, chain order
  std::vector<double> t;                 ///< seconds
  Eigen::MatrixXd q;                     ///< one row per sample, one column per joint
  std::vector<std::size_t> lines;        ///< 1-based line of each sample
  std::vector<std::string> labels;       ///< empty, or one per sample

  std::size_t size() const { return t.size(); }
  Eigen::VectorXd sample(std::size_t i) const {
    return q.row(static_cast<Eigen::Index>(i)).transpose();
  }
};

/// Parses a joint log held in `text`; `joint_names` are the columns to read.
JointLog parse_joint_csv(std::string_view text, const std::string& source,
                         const std::vector<std::string>& joint_names);

/// The same for a file. \throw InputError(path, 0, ...) when it is unreadable.
JointLog read_joint_csv(const std::filesystem::path& path,
                        const std::vector<std::string>& joint_names);

/// True when the file's first non-blank line is a CSV header with a `t`
/// column but without the pose columns (px ... qz) and with some other
/// column: a joint log given where a pose stream is expected. False when the
/// file cannot be read (the pose reader then says why).
bool looks_like_joint_log(const std::filesystem::path& path);

/// Header t,<joints...>[,label], 17 significant digits, so parsing gives back
/// the same doubles. Labels are quoted when they need it.
void write_joint_csv(std::ostream& out, const JointLog& log);

}  // namespace contactid::robot
