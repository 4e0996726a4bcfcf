#pragma once
// JSON Schemas (draft 2020-12) of study files and run configs, generated from the parameter
// tables (parameter_table.hpp) and the study kinds' key lists, for editors and CI
// (studies/schema/, `sweep schema`). The schema checks names, types, defaults and the
// engine's absolute bounds (parameter_schema.hpp); the ranges that depend on other values
// (h >= d, ...) stay the parser's, whose messages name the file and the JSON path.

#include <nlohmann/json.hpp>
#include <string>

namespace sweep::orchestrator {

/// A study file (studies/*.json).
nlohmann::json study_file_schema();
/// A run config (`sweep simulate CONFIG.json`): "model", "run", "scenario", "description".
nlohmann::json run_config_schema();
/// The key tables of studies/README.md ("Keys of the blocks"), made from study_file_schema():
/// per block every key's type, default, bounds and description (`sweep schema markdown`).
std::string key_tables_markdown();

}  // namespace sweep::orchestrator
