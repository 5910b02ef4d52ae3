// Typed reading of yaml-cpp nodes that never throws: a value of the wrong
// shape is recorded as a problem (with its line and key path) and reading goes
// on, so that one pass finds every problem of a file. Every key and list item
// read has its line recorded under its key path.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "problem_list.hpp"

namespace contactid::task_detail {

/// 1-based line of a node, 0 when yaml-cpp has no position for it.
std::size_t node_line(const YAML::Node& node);

struct Context {
  ProblemList& problems;
  std::map<std::string, std::size_t, std::less<>>& lines;
};

/// A key of a mapping with its value, the key's line and the value's path.
struct Entry {
  std::string key;
  YAML::Node value;
  std::size_t line = 0;
  std::string path;
};

/// A name in a list, with its line.
struct Item {
  std::string name;
  std::size_t line = 0;
};

/// The entries of a mapping in file order. A non-scalar or repeated key is an
/// error and is skipped; so is a key not in `allowed` unless `allowed` is
/// empty (then any key is a user-chosen name). A null node is an empty
/// mapping; anything else that is not a mapping is an error (empty result).
std::vector<Entry> read_map(Context& ctx, const YAML::Node& node, std::size_t line,
                            const std::string& path, const std::vector<std::string>& allowed);

/// A name: a non-empty scalar of letters, digits, '_', '-' and '.', since
/// names end up in CSV and JSON files and in messages.
std::optional<std::string> read_name(Context& ctx, const YAML::Node& node, std::size_t line,
                                     const std::string& path);

/// The same rule for a name that is a key (a user-chosen contact or state).
bool check_name(Context& ctx, const std::string& name, std::size_t line, const std::string& path);

/// Any scalar as text.
std::optional<std::string> read_text(Context& ctx, const YAML::Node& node, std::size_t line,
                                     const std::string& path);

/// An integer scalar (no fraction, no exponent).
std::optional<long long> read_integer(Context& ctx, const YAML::Node& node, std::size_t line,
                                      const std::string& path);

/// A finite number.
std::optional<double> read_number(Context& ctx, const YAML::Node& node, std::size_t line,
                                  const std::string& path);

/// true or false (also True/TRUE, False/FALSE: YAML 1.2's spellings). yaml-cpp
/// would also take yes/no/on/off/y/n, YAML 1.1's, which read as words: a
/// value `no` meant as a name would silently turn a feature off.
std::optional<bool> read_bool(Context& ctx, const YAML::Node& node, std::size_t line,
                              const std::string& path);

/// One of `choices`, as its index.
std::optional<std::size_t> read_choice(Context& ctx, const YAML::Node& node, std::size_t line,
                                       const std::string& path,
                                       const std::vector<std::string>& choices);

/// A sequence of names (null: empty). Items are recorded as path[i]; a
/// repeated name is an error and kept once. nullopt when not a sequence.
std::optional<std::vector<Item>> read_name_list(Context& ctx, const YAML::Node& node,
                                                std::size_t line, const std::string& path);

}  // namespace contactid::task_detail
