#include "text_scan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "contactid/errors.hpp"

namespace contactid::io::detail {

namespace {
constexpr std::string_view kBom = "\xEF\xBB\xBF";
constexpr std::string_view kBlanks = " \t\r\v\f";
constexpr std::size_t kMessageQuoteLimit = 40;
}  // namespace

std::string_view strip_bom(std::string_view text) {
  if (text.starts_with(kBom)) text.remove_prefix(kBom.size());
  return text;
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

bool is_blank(std::string_view line) {
  return line.find_first_not_of(kBlanks) == std::string_view::npos;
}

bool is_comment(std::string_view line) {
  const auto first = line.find_first_not_of(kBlanks);
  return first != std::string_view::npos && line[first] == '#';
}

std::size_t count_lines(std::string_view text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
}

bool LineCursor::next(std::string_view& line) {
  if (rest_.empty()) return false;
  const auto end = rest_.find('\n');
  if (end == std::string_view::npos) {
    line = rest_;
    rest_ = {};
  } else {
    line = rest_.substr(0, end);
    rest_.remove_prefix(end + 1);
  }
  if (line.ends_with('\r')) line.remove_suffix(1);
  ++number_;
  return true;
}

InputError note_if_truncated(const InputError& error, std::string_view text) {
  text = strip_bom(text);
  if (text.empty() || text.ends_with('\n')) return error;
  const auto last_line = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  if (error.line() != last_line) return error;
  return InputError(error.file(), error.line(),
                    error.reason() +
                        " (this is the last line and no line break ends it: the file may have "
                        "been cut short while being written)");
}

double parse_number(std::string_view field, std::string_view column, const std::string& source,
                    std::size_t line) {
  const std::string_view text = trim(field);
  std::string_view digits = text;
  // from_chars rejects the '+' that many writers put before exponents' bases.
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' && digits[1] != '+') {
    digits.remove_prefix(1);
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  const std::string prefix = "column '" + std::string(column) + "': ";
  if (ec == std::errc::result_out_of_range) {
    throw InputError(source, line, prefix + quote_for_message(text) + " is out of range of double");
  }
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    throw InputError(source, line, prefix + quote_for_message(text) + " is not a number");
  }
  if (std::isnan(value)) throw InputError(source, line, prefix + "NaN is not allowed");
  if (std::isinf(value)) throw InputError(source, line, prefix + "infinity is not allowed");
  return value;
}

std::string format_shortest(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

std::string quote_for_message(std::string_view text) {
  if (text.size() <= kMessageQuoteLimit) return "'" + std::string(text) + "'";
  return "'" + std::string(text.substr(0, kMessageQuoteLimit)) + "...'";
}

}  // namespace contactid::io::detail
