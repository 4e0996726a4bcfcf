#pragma once
// The values of a swept parameter as a study file gives them: a number, a list, a range
// {"from", "to", "step"} or {"from", "to", "count", "scale": "linear"|"log"}, or a list mixing
// numbers and ranges (e.g. coarse far from a transition, fine near it).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sweep::orchestrator {

/// The values in ascending order, duplicates (within 1e-9 relative) removed. Throws
/// ConfigError naming `file` and the JSON path for an empty list, an empty or inverted
/// range, a zero or wrong-signed step, a non-number.
std::vector<double> parse_value_list(const nlohmann::json& spec, const std::string& file,
                                     const std::string& json_path);

}  // namespace sweep::orchestrator
