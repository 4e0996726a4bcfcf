#pragma once
// The JSON run configuration shared by `sweep simulate` and study files:
//   {"model": {physical parameters, flat, MODEL.md names}, "run": {run control}}
// Parsed into the engine's typed parameters, with errors that name the file, the JSON path
// of the field and what is allowed.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sweep/engine/parameters.hpp"
#include "sweep/engine/run_protocol.hpp"

namespace sweep::orchestrator {

/// Bad user input; what() reads "FILE: /json/path: what is wrong; what is allowed".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunConfig {
  engine::SimulationParams sim;
  engine::RunControl control;
};

/// Keys accepted in "model" and "run" (for the README and for suggestions).
const std::vector<std::string>& model_keys();
const std::vector<std::string>& run_keys();

/// Parses a run config object found at `json_path` inside `file`. Missing keys take the
/// defaults of the engine's structs; engine validation errors become ConfigErrors.
RunConfig parse_run_config(const nlohmann::json& config, const std::string& file,
                           const std::string& json_path = "");
/// Reads and parses a run config file.
RunConfig load_run_config(const std::string& file);
/// Reads a JSON file; a parse error becomes a ConfigError with line and column.
nlohmann::json read_json_file(const std::string& file);

/// Fully resolved parameters (defaults applied, R and N derived), keys sorted: the identity
/// of a run's physics, to be hashed.
nlohmann::json canonical_json(const RunConfig& config);

/// The known key nearest to `key` by edit distance ("" if none is close).
std::string closest_key(const std::string& key, const std::vector<std::string>& known);
/// Throws ConfigError for the first key of `object` not in `known`, suggesting the closest.
void reject_unknown_keys(const nlohmann::json& object, const std::vector<std::string>& known,
                         const std::string& file, const std::string& json_path);
/// "FILE: PATH: message".
[[noreturn]] void fail(const std::string& file, const std::string& json_path,
                       const std::string& message);

}  // namespace sweep::orchestrator
