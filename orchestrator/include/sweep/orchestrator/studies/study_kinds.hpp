#pragma once
// Study files: read, dispatch on "kind" through one registry of kinds (which the JSON Schema
// reads too), validate completely (every run's parameters) before anything touches the
// database.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sweep/orchestrator/studies/study.hpp"

namespace sweep::orchestrator {

/// One kind of study: the name a study file gives as "kind", its parser and its keys.
struct StudyKind {
  std::string name;
  std::unique_ptr<Study> (*parse)(const nlohmann::json& document, const std::string& file);
  const std::vector<std::string>& (*keys)();
};

/// Every study kind: "hysteresis" HysteresisStudy, "grid" GridStudy, "impulse_bisection"
/// ImpulseBisectionStudy.
const std::vector<StudyKind>& study_kind_registry();
/// Their names, in the registry's order.
const std::vector<std::string>& study_kinds();
/// The kind of that name; nullptr for an unknown name.
const StudyKind* find_study_kind(const std::string& name);

/// Parses a study document; throws ConfigError naming `file` and the JSON path.
std::unique_ptr<Study> parse_study(const nlohmann::json& document, const std::string& file);

/// Reads and parses a study file.
std::unique_ptr<Study> load_study(const std::string& file);

}  // namespace sweep::orchestrator
