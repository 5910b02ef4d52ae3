// parse_task_config / load_task_config: YAML text to a checked TaskConfig.
#include "contactid/task/task_config.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "contactid/errors.hpp"
#include "task_reading.hpp"

namespace contactid {
namespace {

template <typename Spec>
const Spec* find_named(const std::vector<Spec>& specs, std::string_view name) {
  for (const Spec& spec : specs)
    if (spec.name == name) return &spec;
  return nullptr;
}

// Counts documents without building them, remembering where the second starts.
class DocumentCounter final : public YAML::EventHandler {
 public:
  int count = 0;
  std::size_t second_line = 0;  // 1-based

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++count == 2) second_line = mark.line < 0 ? 0 : static_cast<std::size_t>(mark.line) + 1;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

std::string_view to_string(FitMethod method) {
  return method == FitMethod::ls ? "ls" : method == FitMethod::tls ? "tls" : "iv";
}

std::string_view to_string(WindowAlignment alignment) {
  switch (alignment) {
    case WindowAlignment::trailing:
      return "trailing";
    case WindowAlignment::leading:
      return "leading";
    case WindowAlignment::centered:
      break;
  }
  return "centered";
}

std::string_view to_string(SegmentationMethod method) {
  return method == SegmentationMethod::paper ? "paper" : "likelihood";
}

std::string_view to_string(BoundaryRule rule) {
  return rule == BoundaryRule::most_likely ? "most_likely" : "posterior_median";
}

std::size_t TaskConfig::line_of(std::string_view key_path) const {
  const auto it = lines.find(key_path);
  return it == lines.end() ? 0 : it->second;
}

const ParameterSpec* TaskConfig::find_parameter(std::string_view name) const {
  return find_named(parameters, name);
}
const ContactSpec* TaskConfig::find_contact(std::string_view name) const {
  return find_named(contacts, name);
}
const StateSpec* TaskConfig::find_state(std::string_view name) const {
  return find_named(states, name);
}

TaskConfig parse_task_config(std::string_view yaml, const std::string& source) {
  const std::string text(yaml);
  YAML::Node root;
  DocumentCounter counter;
  try {
    // yaml-cpp 0.7 (Debian 12) YAML::LoadAll loops forever, allocating, on
    // some malformed input such as a lone ',' (yaml-cpp#1040, fixed in 0.8):
    // count the documents with the event parser, stopping at the second, and
    // load only the first.
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (counter.count < 2 && parser.HandleNextDocument(counter)) {
    }
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // Nothing after a syntax error can be trusted, so this one comes alone.
    const std::size_t line = e.mark.line < 0 ? 0 : static_cast<std::size_t>(e.mark.line) + 1;
    throw ConfigError(source, line, "YAML syntax error: " + e.msg);
  }

  TaskConfig config;
  config.source = source;
  task_detail::ProblemList problems(source);
  task_detail::Context ctx{problems, config.lines};
  if (counter.count > 1)
    problems.error(counter.second_line, "",
                   "a task file holds one YAML document, found more than one");
  const task_detail::ReadStatus status = task_detail::read_task_sections(ctx, root, config);
  task_detail::check_network(problems, status, config);
  problems.throw_if_errors();
  config.warnings = problems.formatted_warnings();
  return config;
}

TaskConfig load_task_config(const std::filesystem::path& path) {
  // A directory opens as a stream on Linux and reads as empty text.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path.string(), 0, "is a directory, not a task file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string(), 0, "cannot open the task file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path.string(), 0, "cannot read the task file");
  return parse_task_config(text.str(), path.string());
}

}  // namespace contactid
