// Splitting one CSV line into fields (the robot library's own, small reader:
// the core's is private to it). Quoted fields lose their quotes and have ""
// turned into "; unquoted fields are trimmed of spaces and tabs.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace contactid::robot::detail {

/// \throw InputError(source, line, ...) on an unterminated quote or text
///        after a closing quote.
std::vector<std::string> split_csv_line(std::string_view line, const std::string& source,
                                        std::size_t line_number);

/// The line without a trailing '\r' (CRLF files) and, on the first line, a
/// UTF-8 byte-order mark.
std::string_view clean_line(std::string_view line, bool first);

bool is_blank(std::string_view line);

}  // namespace contactid::robot::detail
