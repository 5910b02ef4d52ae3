#include "csv_line.hpp"

#include "contactid/errors.hpp"

namespace contactid::robot::detail {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

std::vector<std::string> split_csv_line(std::string_view line, const std::string& source,
                                        std::size_t line_number) {
  std::vector<std::string> fields;
  std::size_t pos = 0;
  while (true) {
    while (pos < line.size() && is_space(line[pos])) ++pos;
    std::string field;
    if (pos < line.size() && line[pos] == '"') {
      ++pos;
      bool closed = false;
      while (pos < line.size()) {
        if (line[pos] == '"') {
          if (pos + 1 < line.size() && line[pos + 1] == '"') {
            field += '"';
            pos += 2;
            continue;
          }
          ++pos;
          closed = true;
          break;
        }
        field += line[pos++];
      }
      if (!closed)
        throw InputError(source, line_number,
                         "field " + std::to_string(fields.size() + 1) + ": unterminated quote");
      while (pos < line.size() && is_space(line[pos])) ++pos;
      if (pos < line.size() && line[pos] != ',')
        throw InputError(
            source, line_number,
            "field " + std::to_string(fields.size() + 1) + ": text after the closing quote");
    } else {
      const std::size_t comma = line.find(',', pos);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      field = std::string(trim(line.substr(pos, end - pos)));
      pos = end;
    }
    fields.push_back(std::move(field));
    if (pos >= line.size()) break;
    ++pos;  // the comma
    if (pos == line.size()) {
      fields.emplace_back();  // "a,b," ends with an empty field
      break;
    }
  }
  return fields;
}

std::string_view clean_line(std::string_view line, bool first) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (first && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
  return line;
}

bool is_blank(std::string_view line) { return trim(line).empty(); }

}  // namespace contactid::robot::detail
