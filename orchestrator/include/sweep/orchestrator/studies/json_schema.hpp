#pragma once
// JSON Schemas (draft 2020-12) of study files and run configs, generated from the parameter
// tables (parameter_table.hpp) and the study kinds' key lists, for editors and CI
// (studies/schema/, `sweep schema`). The schema checks names, types and whole-number
// bounds; the ranges that depend on other values (h >= d, ...) stay the parser's, whose
// messages name the file and the JSON path.

#include <nlohmann/json.hpp>

namespace sweep::orchestrator {

/// A study file (studies/*.json).
nlohmann::json study_file_schema();
/// A run config (`sweep simulate CONFIG.json`): "model", "run", "scenario", "description".
nlohmann::json run_config_schema();

}  // namespace sweep::orchestrator
