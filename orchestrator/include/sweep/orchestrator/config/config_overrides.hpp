#pragma once
// `--set key=value` on `sweep run` and `sweep simulate`: changes to a study file or run
// config as read, before it is checked, so that a value set here is checked (and its
// errors named) like one written in the file.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sweep::orchestrator {

/// Applies each "path=value" to `document`: the path's keys are separated by '.' or '/'
/// ("model.Cv", "run/steady_state/max_time"), missing objects are created, the value is
/// JSON where it parses as JSON ("12", "[6, 9]", "true") and a string otherwise. A model
/// key replaces its other spelling (h <-> h_over_d). Throws ConfigError naming the
/// assignment for a missing '=', an empty key or a path through a value that is not an
/// object.
void apply_overrides(nlohmann::json& document, const std::vector<std::string>& assignments);

/// The assignments as command-line options again ("--set 'model.Cv=12'"), for hints.
std::string overrides_as_options(const std::vector<std::string>& assignments);

}  // namespace sweep::orchestrator
