#include "sweep/orchestrator/studies/study_kinds.hpp"

#include "sweep/orchestrator/studies/grid_study.hpp"
#include "sweep/orchestrator/studies/hysteresis_study.hpp"
#include "sweep/orchestrator/studies/impulse_bisection_study.hpp"

namespace sweep::orchestrator {
namespace {

template <typename Kind>
std::unique_ptr<Study> parse_as(const nlohmann::json& document, const std::string& file) {
  return Kind::parse(document, file);
}

std::string allowed_kinds() {
  std::string text;
  for (const std::string& name : study_kinds()) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

const std::vector<StudyKind>& study_kind_registry() {
  static const std::vector<StudyKind> registry = {
      {"hysteresis", &parse_as<HysteresisStudy>, &HysteresisStudy::keys},
      {"grid", &parse_as<GridStudy>, &GridStudy::keys},
      {"impulse_bisection", &parse_as<ImpulseBisectionStudy>, &ImpulseBisectionStudy::keys},
  };
  return registry;
}

const std::vector<std::string>& study_kinds() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const StudyKind& kind : study_kind_registry()) out.push_back(kind.name);
    return out;
  }();
  return names;
}

const StudyKind* find_study_kind(const std::string& name) {
  for (const StudyKind& kind : study_kind_registry())
    if (kind.name == name) return &kind;
  return nullptr;
}

std::unique_ptr<Study> parse_study(const nlohmann::json& document, const std::string& file) {
  if (!document.is_object())
    fail(file, "", std::string("a study file holds a JSON object, got ") + document.type_name());
  if (!document.contains("kind"))
    fail(file, "/kind", "missing; allowed values: " + allowed_kinds());
  const nlohmann::json& kind = document.at("kind");
  if (!kind.is_string())
    fail(file, "/kind", "expected a string (" + allowed_kinds() + "), got " + kind.dump());
  const std::string name = kind.get<std::string>();
  if (const StudyKind* known = find_study_kind(name)) return known->parse(document, file);
  const std::string near = closest_key(name, study_kinds());
  fail(file, "/kind",
       "unknown kind \"" + name + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
           "; allowed values: " + allowed_kinds());
}

std::unique_ptr<Study> load_study(const std::string& file) {
  return parse_study(read_json_file(file), file);
}

}  // namespace sweep::orchestrator
