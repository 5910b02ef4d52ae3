// Allocation-free scanning helpers shared by the pose parsers: lines as views
// into the caller's buffer, trimming, and whole-field number conversion.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "contactid/errors.hpp"

namespace contactid::io::detail {

/// `text` without a leading UTF-8 byte-order mark.
std::string_view strip_bom(std::string_view text);

/// `s` without leading and trailing spaces and tabs.
std::string_view trim(std::string_view s);

/// True when `line` holds nothing but whitespace.
bool is_blank(std::string_view line);

/// True when the first non-blank character of `line` is '#'.
bool is_comment(std::string_view line);

/// An upper bound on the number of lines of `text` (for reserving storage).
std::size_t count_lines(std::string_view text);

/// Walks a text line by line. Lines end at "\n"; a "\r" before it is dropped,
/// so CRLF files read like LF files. A final newline does not start a line.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : rest_(strip_bom(text)) {}

  /// Stores the next line in `line`; false when the text is exhausted.
  bool next(std::string_view& line);

  /// 1-based number of the line last returned by next().
  std::size_t number() const { return number_; }

 private:
  std::string_view rest_;
  std::size_t number_ = 0;
};

/// `error` with a note that its line may have been cut short, when that line
/// is the last of `text` and no line break ends it (how a file cut off in the
/// middle of a write ends); otherwise `error` as it is.
InputError note_if_truncated(const InputError& error, std::string_view text);

/// Converts the whole of `field` (surrounding spaces ignored, optional '+')
/// to a finite double.
/// \throw InputError(source, line, "column 'px': 'abc' is not a number"), or
///        a NaN / infinity / out-of-range reason naming the column.
double parse_number(std::string_view field, std::string_view column, const std::string& source,
                    std::size_t line);

/// Shortest text that reads back as `value` (for messages).
std::string format_shortest(double value);

/// `text` in single quotes, cut short when long, for quoting input in messages.
std::string quote_for_message(std::string_view text);

}  // namespace contactid::io::detail
