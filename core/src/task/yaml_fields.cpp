#include "yaml_fields.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace contactid::task_detail {
namespace {

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "nothing";
  }
}

std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// The node's own line when it has one, else the line of its key.
std::size_t value_line(const YAML::Node& node, std::size_t fallback) {
  const std::size_t own = node_line(node);
  return own != 0 ? own : fallback;
}

bool is_name_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

}  // namespace

std::size_t node_line(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? 0 : static_cast<std::size_t>(mark.line) + 1;
}

std::vector<Entry> read_map(Context& ctx, const YAML::Node& node, std::size_t line,
                            const std::string& path, const std::vector<std::string>& allowed) {
  std::vector<Entry> entries;
  if (!node.IsDefined() || node.IsNull()) return entries;
  if (!node.IsMap()) {
    ctx.problems.error(value_line(node, line), path, "expected a mapping, got " + describe(node));
    return entries;
  }
  std::map<std::string, std::size_t> first_line;
  for (const auto& kv : node) {
    const std::size_t key_line = value_line(kv.first, line);
    if (!kv.first.IsScalar()) {
      ctx.problems.error(key_line, path, "a key must be a plain name, got " + describe(kv.first));
      continue;
    }
    const std::string key = kv.first.Scalar();
    const std::string key_path = child_path(path, key);
    if (auto [it, fresh] = first_line.emplace(key, key_line); !fresh) {
      // yaml-cpp keeps both copies; reading on would take the first silently.
      ctx.problems.error(
          key_line, key_path,
          "duplicate key '" + key + "' (first at line " + std::to_string(it->second) + ")");
      continue;
    }
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string reason = "unknown key '" + key + "'";
      if (auto close = closest_match(key, allowed, 2)) reason += "; did you mean '" + *close + "'?";
      reason += " (allowed: " + join_names(allowed) + ")";
      ctx.problems.error(key_line, key_path, reason);
      continue;
    }
    ctx.lines[key_path] = key_line;
    entries.push_back(Entry{key, kv.second, key_line, key_path});
  }
  return entries;
}

std::optional<std::string> read_text(Context& ctx, const YAML::Node& node, std::size_t line,
                                     const std::string& path) {
  if (node.IsScalar()) return node.Scalar();
  ctx.problems.error(value_line(node, line), path, "expected a text value, got " + describe(node));
  return std::nullopt;
}

std::optional<std::string> read_name(Context& ctx, const YAML::Node& node, std::size_t line,
                                     const std::string& path) {
  if (!node.IsScalar() || node.Scalar().empty()) {
    ctx.problems.error(value_line(node, line), path, "expected a name, got " + describe(node));
    return std::nullopt;
  }
  if (!check_name(ctx, node.Scalar(), value_line(node, line), path)) return std::nullopt;
  return node.Scalar();
}

bool check_name(Context& ctx, const std::string& name, std::size_t line, const std::string& path) {
  if (!name.empty() && std::all_of(name.begin(), name.end(), is_name_character)) return true;
  ctx.problems.error(line, path,
                     "invalid name '" + name + "': use only letters, digits, '_', '-' and '.'");
  return false;
}

std::optional<long long> read_integer(Context& ctx, const YAML::Node& node, std::size_t line,
                                      const std::string& path) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    long long value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec == std::errc() && end == text.data() + text.size() && !text.empty()) return value;
  }
  ctx.problems.error(value_line(node, line), path, "expected an integer, got " + describe(node));
  return std::nullopt;
}

std::optional<double> read_number(Context& ctx, const YAML::Node& node, std::size_t line,
                                  const std::string& path) {
  double value = 0.0;
  if (node.IsScalar() && YAML::convert<double>::decode(node, value) && std::isfinite(value))
    return value;
  ctx.problems.error(value_line(node, line), path,
                     "expected a finite number, got " + describe(node));
  return std::nullopt;
}

std::optional<bool> read_bool(Context& ctx, const YAML::Node& node, std::size_t line,
                              const std::string& path) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  ctx.problems.error(value_line(node, line), path, "expected true or false, got " + describe(node));
  return std::nullopt;
}

std::optional<std::size_t> read_choice(Context& ctx, const YAML::Node& node, std::size_t line,
                                       const std::string& path,
                                       const std::vector<std::string>& choices) {
  if (node.IsScalar()) {
    for (std::size_t i = 0; i < choices.size(); ++i)
      if (node.Scalar() == choices[i]) return i;
  }
  std::string reason = "expected one of " + join_names(choices) + ", got " + describe(node);
  ctx.problems.error(value_line(node, line), path, reason);
  return std::nullopt;
}

std::optional<std::vector<Item>> read_name_list(Context& ctx, const YAML::Node& node,
                                                std::size_t line, const std::string& path) {
  std::vector<Item> items;
  if (!node.IsDefined() || node.IsNull()) return items;
  if (!node.IsSequence()) {
    ctx.problems.error(value_line(node, line), path,
                       "expected a list of names, got " + describe(node));
    return std::nullopt;
  }
  std::map<std::string, std::size_t> first_line;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_path = path + "[" + std::to_string(i) + "]";
    const std::size_t item_line = value_line(node[i], line);
    ctx.lines[item_path] = item_line;
    const auto name = read_name(ctx, node[i], item_line, item_path);
    if (!name) continue;
    if (auto [it, fresh] = first_line.emplace(*name, item_line); !fresh) {
      ctx.problems.error(
          item_line, item_path,
          "'" + *name + "' is listed twice (first at line " + std::to_string(it->second) + ")");
      continue;
    }
    items.push_back(Item{*name, item_line});
  }
  return items;
}

}  // namespace contactid::task_detail
