#include "sweep/orchestrator/config/config_overrides.hpp"

#include "sweep/orchestrator/config/parameter_table.hpp"
#include "sweep/orchestrator/config/run_config.hpp"

namespace sweep::orchestrator {
namespace {

using json = nlohmann::json;

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> keys(1);
  for (char c : path) {
    if (c == '.' || c == '/')
      keys.emplace_back();
    else
      keys.back() += c;
  }
  return keys;
}

// The value as JSON, or else as a string (model.Cv=12 is a number, name=run a string); a
// number no double holds (1e400) is refused as the file's would be, not taken as a string.
json parse_value(const std::string& text, const std::string& assignment) {
  try {
    return json::parse(text);
  } catch (const json::exception& error) {  // 406: out_of_range, a number too large
    if (error.id == 406)
      throw ConfigError("--set '" + assignment + "': number overflow parsing '" + text +
                        "'; allowed: numbers a double holds (|x| < 1.8e308)");
    return json(text);
  }
}

}  // namespace

void apply_overrides(json& document, const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) {
    const std::size_t equals = assignment.find('=');
    const auto refuse = [&](const std::string& why) {
      throw ConfigError("--set '" + assignment + "': " + why);
    };
    if (equals == std::string::npos) refuse("expected key=value, e.g. model.Cv=12");
    const std::vector<std::string> keys = split_path(assignment.substr(0, equals));
    for (const std::string& key : keys)
      if (key.empty()) refuse("an empty key in the path (keys are separated by '.' or '/')");
    if (!document.is_object()) refuse("the file does not hold a JSON object");
    json* object = &document;
    std::string walked;
    for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
      walked += "/" + keys[k];
      json& next = (*object)[keys[k]];
      if (next.is_null()) next = json::object();
      if (!next.is_object()) refuse(walked + " is " + next.dump() + ", not an object");
      object = &next;
    }
    const std::string& last = keys.back();
    if (keys.size() == 2 && keys.front() == "model")
      if (const std::string other = alternative_parameter_key(last); !other.empty())
        object->erase(other);
    (*object)[last] = parse_value(assignment.substr(equals + 1), assignment);
  }
}

std::string overrides_as_options(const std::vector<std::string>& assignments) {
  std::string text;
  for (const std::string& assignment : assignments) text += " --set '" + assignment + "'";
  return text;
}

}  // namespace sweep::orchestrator
