#pragma once
// Reading JSON input the way every sweep file is read: with a path to every value, limits on
// size and depth, and errors that say "FILE: /json/path: what is wrong; what is allowed".
// Used by run configs, study files and the command line's --set.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace sweep::orchestrator {

/// Bad user input; what() reads "FILE: /json/path: what is wrong; what is allowed".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "FILE: PATH: message".
[[noreturn]] void fail(const std::string& file, const std::string& json_path,
                       const std::string& message);

/// `base` + "/" + `key`, the JSON path of a member.
std::string join_path(const std::string& base, const std::string& key);

/// Reads a JSON file (at most 16 MB, nesting at most 64 deep); a parse error becomes a
/// ConfigError with the JSON path of the value at fault.
nlohmann::json read_json_file(const std::string& file);

/// The known key nearest to `key` by edit distance ("" if none is close).
std::string closest_key(const std::string& key, const std::vector<std::string>& known);
/// Throws ConfigError for the first key of `object` not in `known`, suggesting the closest.
void reject_unknown_keys(const nlohmann::json& object, const std::vector<std::string>& known,
                         const std::string& file, const std::string& json_path);

}  // namespace sweep::orchestrator
