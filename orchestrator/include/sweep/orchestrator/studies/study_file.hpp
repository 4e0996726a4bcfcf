#pragma once
// Study files: read, dispatch on "kind", validate completely (every run's parameters)
// before anything touches the database.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {

/// Study kinds and their classes: "hysteresis" HysteresisStudy, "grid" GridStudy,
/// "impulse_bisection" ImpulseBisectionStudy.
const std::vector<std::string>& study_kinds();

/// Parses a study document; throws ConfigError naming `file` and the JSON path.
std::unique_ptr<Study> parse_study(const nlohmann::json& document, const std::string& file);

/// Reads and parses a study file.
std::unique_ptr<Study> load_study(const std::string& file);

}  // namespace sweep::orchestrator
