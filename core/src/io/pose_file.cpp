// read_pose_file: one read into one buffer, then the format's parser.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "contactid/errors.hpp"
#include "contactid/io/pose_io.hpp"
#include "text_scan.hpp"

namespace contactid::io {

namespace {

std::string lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

// Without a telling extension, the first data line decides: CSV headers and
// rows have commas, TUM lines never do.
bool looks_like_csv(std::string_view text) {
  detail::LineCursor lines(text);
  std::string_view line;
  while (lines.next(line)) {
    if (detail::is_blank(line) || detail::is_comment(line)) continue;
    return line.find(',') != std::string_view::npos;
  }
  return false;
}

std::string read_all(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(name, 0, "cannot open pose file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(name, 0, std::string("cannot open pose file: ") + std::strerror(errno));
  }
  // Reserve from the file size, then read to the end: pipes and files that
  // grow while being read have no reliable size.
  std::string buffer;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) buffer.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    buffer.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(name, 0, "cannot read pose file: read failed");
  return buffer;
}

}  // namespace

Trajectory read_pose_file(const std::filesystem::path& path) {
  const std::string buffer = read_all(path);
  const std::string name = path.string();
  const std::string extension = lower(path.extension().string());
  if (extension == ".tum") return parse_pose_tum(buffer, name);
  if (extension == ".csv") return parse_pose_csv(buffer, name);
  return looks_like_csv(buffer) ? parse_pose_csv(buffer, name) : parse_pose_tum(buffer, name);
}

}  // namespace contactid::io
