#include "csv_fields.hpp"

#include "contactid/errors.hpp"
#include "text_scan.hpp"

namespace contactid::io::detail {

bool CsvFieldReader::next(CsvField& field) {
  if (done_) return false;
  ++index_;
  std::size_t pos = line_.find_first_not_of(" \t", pos_);
  if (pos == std::string_view::npos) pos = line_.size();

  if (pos < line_.size() && line_[pos] == '"') {
    const std::size_t open = pos;
    std::size_t close = open + 1;
    for (;;) {
      close = line_.find('"', close);
      if (close == std::string_view::npos) {
        throw InputError(source_, line_number_,
                         "field " + std::to_string(index_) + ": unterminated quote");
      }
      if (close + 1 < line_.size() && line_[close + 1] == '"') {
        close += 2;  // an escaped quote, not the end
        continue;
      }
      break;
    }
    field.text = line_.substr(open + 1, close - open - 1);
    field.quoted = true;
    pos = line_.find_first_not_of(" \t", close + 1);
    if (pos == std::string_view::npos) pos = line_.size();
    if (pos < line_.size() && line_[pos] != ',') {
      throw InputError(source_, line_number_,
                       "field " + std::to_string(index_) + ": unexpected text " +
                           quote_for_message(line_.substr(pos)) + " after a closing quote");
    }
  } else {
    const std::size_t comma = line_.find(',', pos);
    const std::size_t end = comma == std::string_view::npos ? line_.size() : comma;
    field.text = trim(line_.substr(pos, end - pos));
    field.quoted = false;
    pos = end;
  }

  if (pos >= line_.size()) {
    done_ = true;
  } else {
    pos_ = pos + 1;  // past the comma; a comma at the very end still opens an empty field
  }
  return true;
}

std::string unescape_csv(const CsvField& field) {
  if (!field.quoted) return std::string(field.text);
  std::string out;
  out.reserve(field.text.size());
  for (std::size_t i = 0; i < field.text.size(); ++i) {
    out.push_back(field.text[i]);
    if (field.text[i] == '"') ++i;  // the reader only accepts quotes in "" pairs
  }
  return out;
}

}  // namespace contactid::io::detail
