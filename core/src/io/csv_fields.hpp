// Splitting one CSV line into fields without copying: each field is a view
// into the line, with its quotes removed but "" escapes left in place (only
// labels need them undone, see unescape_csv).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace contactid::io::detail {

struct CsvField {
  std::string_view text;  ///< trimmed; for a quoted field, the part inside the quotes
  bool quoted = false;
};

/// Reads the fields of one line in order. "a,,b," has four fields, the
/// second and fourth empty.
class CsvFieldReader {
 public:
  CsvFieldReader(std::string_view line, const std::string& source, std::size_t line_number)
      : line_(line), source_(source), line_number_(line_number) {}

  /// Stores the next field in `field`; false after the last one.
  /// \throw InputError on an unterminated quote or text after a closing quote.
  bool next(CsvField& field);

 private:
  std::string_view line_;
  std::size_t pos_ = 0;
  bool done_ = false;
  std::size_t index_ = 0;  // 1-based number of the field being read, for messages
  const std::string& source_;
  std::size_t line_number_;
};

/// The value of a field: for a quoted one, "" becomes ".
std::string unescape_csv(const CsvField& field);

}  // namespace contactid::io::detail
